; coevolution-novelty seed 8118: champion chosen on validation (checkpoint 40)
(turn (* (- (abs 0.5) (abs (+ (look-for-obstacle 0.1) 0.1))) (iflte 0.5 (- (look-for-obstacle 0) (- 0 0.01)) (turn (+ 0.5 (* (- (+ 0 0.01) (abs (+ 0.5 0.01))) (* 0.1 0.1)))) 0.01)))
