;; critter 23932, epoch 23
(iflte (turn (- (% (look-for-obstacle (abs 0.01)) (abs 0.01)) (turn (* 0.1 (look-for-obstacle 0.1))))) 2 (% 0 0.01) (* (- (- (turn (turn 0.01)) (abs (turn 2))) (turn (* 0.1 (look-for-obstacle 0.1)))) 2))
