; randomised-k5 seed 8001: champion chosen on validation (checkpoint 40)
(look-for-obstacle (+ (iflte (iflte (% 0 0.5) (abs 0.5) (iflte 2 0.01 0.1 0.1) (- 2 0.01)) (look-for-obstacle (abs 2)) (turn (+ 0 2)) (- (* 0.5 0.01) (% 0.01 2))) (% (- (look-for-obstacle (iflte (+ 0 2) 2 (- 0.1 2) (look-for-obstacle 0.1))) (% 0.01 0.5)) (iflte (abs 0) (abs 2) (look-for-obstacle 0) (% 0.01 2)))))
