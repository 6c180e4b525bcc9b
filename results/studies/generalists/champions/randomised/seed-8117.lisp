; randomised seed 8117: champion chosen on validation (checkpoint 40)
(- (* 0.01 (iflte (iflte (* 0.5 0.01) (abs (look-for-obstacle (* 0.1 0.01))) (- 0 2) (abs 2)) (look-for-obstacle (- 0 2)) (iflte (look-for-obstacle 0) (abs 0.1) (* 0 0.1) (turn 2)) (% (abs 2) (turn 0)))) (look-for-obstacle 0))
