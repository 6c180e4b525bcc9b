; randomised seed 8123: champion chosen on validation (checkpoint 40)
(abs (+ (iflte (iflte 0 2 0.1 0) (- (look-for-obstacle 0) (% 0.1 (% 0.1 0))) (% (turn 0.1) 0.1) (turn (* 0.1 0.01))) (+ 0.1 0.01)))
