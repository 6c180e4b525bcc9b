; randomised seed 8110: champion chosen on validation (checkpoint 40)
(% (abs (iflte 0.1 (look-for-obstacle 0) 2 2)) (+ (turn (abs 0)) (turn (look-for-obstacle (% 0.1 0.01)))))
