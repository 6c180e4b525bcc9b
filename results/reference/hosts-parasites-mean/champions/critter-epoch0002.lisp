;; critter 2290, epoch 2
(turn (% (* (- (abs (+ 2 0.5)) (look-for-obstacle (look-for-obstacle (% (* (- 0.5 0) (look-for-obstacle 0)) (iflte 0 2 0.1 0.5))))) (look-for-obstacle 0)) (- (- 0 0.01) (* 0.1 0.5))))
