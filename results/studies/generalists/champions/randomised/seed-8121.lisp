; randomised seed 8121: champion chosen on validation (checkpoint 40)
(+ (turn (look-for-obstacle (% 0.01 (+ (abs (% (+ 0 0.5) 2)) (look-for-obstacle (look-for-obstacle 2)))))) (% (look-for-obstacle (% 0.01 0.01)) (look-for-obstacle (* (look-for-obstacle 0) (iflte 2 0.1 0.01 0.1)))))
