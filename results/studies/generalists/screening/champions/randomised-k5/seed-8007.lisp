; randomised-k5 seed 8007: champion chosen on validation (checkpoint 40)
(- (look-for-obstacle (look-for-obstacle 0)) (+ (turn (look-for-obstacle (* (+ 0 0) 0))) (look-for-obstacle 0)))
