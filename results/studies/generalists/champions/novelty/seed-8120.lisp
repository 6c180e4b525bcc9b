; novelty seed 8120: champion chosen on validation (checkpoint 40)
(iflte (look-for-obstacle (* (iflte 0 0.1 0.5 (* 2 0.01)) 0.01)) 0.5 (abs (turn (- 0 (abs (* 0.01 (look-for-obstacle 0.01)))))) (turn (* (- (+ 0 (- (+ 0.1 0.01) 0)) (abs (look-for-obstacle 0.01))) (abs (look-for-obstacle 0.01)))))
