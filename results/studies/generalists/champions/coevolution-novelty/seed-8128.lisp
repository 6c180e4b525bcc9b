; coevolution-novelty seed 8128: champion chosen on validation (checkpoint 40)
(iflte 0.01 (- (look-for-obstacle 0.01) (% 0.1 0.5)) (turn (look-for-obstacle 0.01)) (iflte (* 2 (* (* (turn (* (* 0.01 0.1) (+ 2 0.01))) (look-for-obstacle 0.01)) (% (abs 0.01) (* 2 (* (% (- (look-for-obstacle 2) (% 0.1 0.5)) (abs 0)) (abs 0.1)))))) 0.5 0.5 0.1))
