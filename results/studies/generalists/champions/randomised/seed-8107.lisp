; randomised seed 8107: champion chosen on validation (checkpoint 38)
(iflte (look-for-obstacle 2) (look-for-obstacle 0.5) (iflte (- 0.5 0.01) (* (look-for-obstacle (- (- (abs (* 0.01 0.5)) (+ 2 0)) (+ 0.01 0))) (abs (* (iflte 0.1 2 0.5 0.1) (look-for-obstacle 0)))) (iflte 2 (* 0.1 0.5) 0.5 0.01) (look-for-obstacle 0)) (turn (abs (look-for-obstacle (% 2 0.1)))))
