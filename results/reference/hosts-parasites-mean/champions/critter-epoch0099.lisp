;; critter 90695, epoch 99
(turn (% (* (look-for-obstacle (+ 2 0.01)) (+ (% 0.1 (iflte 0.1 0.1 0 2)) (- (turn 0) (* 0.01 (+ 0.01 0.5))))) (- (- (% 0.01 (look-for-obstacle 0.01)) (iflte 0.1 0 0.01 (iflte (* 0.01 0.01) (* 0 0.01) (look-for-obstacle (% 0.01 0.01)) (look-for-obstacle (iflte 0 (abs 0) 0.1 0.5))))) (% 0.01 0.5))))
