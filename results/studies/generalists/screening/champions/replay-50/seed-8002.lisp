; replay-50 seed 8002: champion chosen on validation (checkpoint 40)
(iflte (abs 0.5) (+ (iflte (abs 0.5) (abs 0) (% (look-for-obstacle 2) (abs 0.5)) (look-for-obstacle 2)) (look-for-obstacle (% (iflte 0.5 0.5 0.1 2) (abs 2)))) (turn (iflte (+ 0.01 (iflte (+ (* 2 0.5) (* 0.1 0.5)) 2 0 0.1)) (abs 0) (abs (look-for-obstacle 0.5)) (look-for-obstacle 2))) (* 0.01 0.5))
