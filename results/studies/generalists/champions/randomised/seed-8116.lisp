; randomised seed 8116: champion chosen on validation (checkpoint 40)
(turn (* (iflte (- 0.1 0) (look-for-obstacle 0) (turn (* (look-for-obstacle (% 0.01 0)) (% 0 0))) (- 0 (iflte 0.5 0.01 0.1 0.1))) (abs (* 0.5 0))))
