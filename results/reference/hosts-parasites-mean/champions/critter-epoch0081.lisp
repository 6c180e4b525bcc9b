;; critter 80918, epoch 81
(turn (% (* (look-for-obstacle (+ 2 0.01)) (+ (% 0.1 (iflte 0.1 0.1 0 2)) (* (look-for-obstacle 0.1) (look-for-obstacle (look-for-obstacle 0.01))))) (- (- (% 0.01 (look-for-obstacle 0.01)) (iflte 0.1 0 0.01 0.01)) (% 0.01 0.5))))
