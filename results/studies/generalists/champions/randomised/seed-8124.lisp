; randomised seed 8124: champion chosen on validation (checkpoint 40)
(iflte (look-for-obstacle 2) (+ (- 0.1 (look-for-obstacle (look-for-obstacle (look-for-obstacle 0)))) (iflte 2 (* 0.1 0.1) (- (+ 2 0) (+ (% 0 0.5) 0)) 0.1)) 0.5 (% (turn 2) 0.01))
