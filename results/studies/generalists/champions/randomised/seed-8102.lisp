; randomised seed 8102: champion chosen on validation (checkpoint 40)
(iflte (% 0.5 2) (+ 2 2) (% (+ (% 0 0) (* 2 0.5)) (turn (* (look-for-obstacle 0.01) (- (iflte (- (iflte 0.01 0.5 2 0.1) (- 0 0.01)) 0 0.1 0) (+ 0.1 0.01))))) (look-for-obstacle 0))
