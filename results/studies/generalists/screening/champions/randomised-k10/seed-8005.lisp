; randomised-k10 seed 8005: champion chosen on validation (checkpoint 40)
(iflte (* (% (iflte (+ 0.1 0.01) (look-for-obstacle 2) (turn 2) (look-for-obstacle 2)) (* 0.01 0)) (abs (look-for-obstacle 2))) (* 0.01 0.5) (abs 0.01) 0.1)
