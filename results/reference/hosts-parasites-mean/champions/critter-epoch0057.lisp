;; critter 55637, epoch 57
(turn (iflte (turn (- (- 0 (look-for-obstacle 0.01)) (look-for-obstacle (- (* 0 0) (% (+ (- (+ (iflte 0.01 0.5 0 0) 0.1) (+ (% 0.01 0.1) (look-for-obstacle 2))) 0.1) 2))))) (% (+ (look-for-obstacle (- (abs (look-for-obstacle 0.01)) (abs (% 0.01 0.5)))) 0.1) 0.5) (* (abs 0.01) (% (* 2 0.01) 2)) 0.1))
