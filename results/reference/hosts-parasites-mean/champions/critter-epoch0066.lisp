;; critter 59752, epoch 66
(turn (% (* (look-for-obstacle (+ 2 0.01)) (* (% 0.01 (turn (% 0.01 2))) (* (+ (+ 0.01 0.5) 0.5) (+ 0.5 0.5)))) (- (* (* (iflte (- (% 0.01 (look-for-obstacle 0.01)) (iflte (- 0 2) 0.01 (look-for-obstacle 0.01) (turn 0))) (abs 0) 0.1 0.5) (look-for-obstacle 0.01)) (% 0.5 0.5)) (% 0.01 0.5))))
