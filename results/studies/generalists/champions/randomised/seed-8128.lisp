; randomised seed 8128: champion chosen on validation (checkpoint 40)
(+ (iflte (turn (* 0.01 0)) (turn (look-for-obstacle 2)) (look-for-obstacle (iflte 0.1 0.1 0.5 0.01)) (iflte (* (* (* (% (iflte 0.01 0 0.5 0.1) (abs 2)) (look-for-obstacle (* 0.5 0))) (% (look-for-obstacle 0.01) (abs 0))) 0.1) (abs 0) (turn (look-for-obstacle 0)) (iflte 0.01 0.5 0.01 0.1))) 0)
