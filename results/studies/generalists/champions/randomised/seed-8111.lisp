; randomised seed 8111: champion chosen on validation (checkpoint 40)
(% (* (iflte 0 (abs (* 0.5 2)) (+ 0 (look-for-obstacle 0.01)) (+ (* (* 0.01 0.1) 2) (abs 2))) (look-for-obstacle 0.01)) (turn (look-for-obstacle 2)))
