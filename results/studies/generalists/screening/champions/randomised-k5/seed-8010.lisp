; randomised-k5 seed 8010: champion chosen on validation (checkpoint 40)
(turn (* (iflte (+ (look-for-obstacle 2) (iflte 0.5 (look-for-obstacle 0) 0.1 0.1)) (look-for-obstacle (iflte 0.5 0.1 0.1 0.1)) (look-for-obstacle 0.01) (% (look-for-obstacle 2) (+ 0.1 2))) (iflte (look-for-obstacle 0.5) (look-for-obstacle 2) 2 (look-for-obstacle 2))))
