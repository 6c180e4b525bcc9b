; novelty seed 8113: champion chosen on validation (checkpoint 40)
(* (iflte (look-for-obstacle (iflte (abs (- (abs 0.01) (abs 2))) (+ 0.1 2) (% 2 0.5) (look-for-obstacle 0.5))) (% (* (* 0.5 0.01) (- 0.1 0.01)) (* 0.5 0.01)) (turn (iflte 0 0.01 2 (look-for-obstacle 0.5))) (abs (look-for-obstacle 0))) (turn (- 0.1 0.5)))
