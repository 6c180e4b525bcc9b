;; critter 53243, epoch 60
(turn (% (look-for-obstacle (- (% 0.01 (look-for-obstacle 0.01)) (iflte 0.1 0 0.01 0.01))) (- (* (* (iflte (* (+ (look-for-obstacle 0.01) 0.1) (look-for-obstacle 0.01)) (look-for-obstacle (look-for-obstacle 0.01)) 0.1 0.5) (look-for-obstacle 0.01)) (% 0.5 0.5)) (% 0.01 0.5))))
