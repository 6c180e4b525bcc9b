; randomised-k10 seed 8008: champion chosen on validation (checkpoint 40)
(turn (% (- (look-for-obstacle (* 0.01 0.1)) (look-for-obstacle (look-for-obstacle 2))) (% (* (+ 2 2) (iflte 0.1 0.01 0.01 0.01)) 2)))
