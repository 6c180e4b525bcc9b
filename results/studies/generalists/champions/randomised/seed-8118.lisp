; randomised seed 8118: champion chosen on validation (checkpoint 40)
(- (iflte (iflte 0.1 0.5 0.5 0.5) (- 0.1 0) (turn 0.1) 0.5) (- (% 0.5 0.5) (abs (iflte (turn (look-for-obstacle (turn 0))) (abs 2) (- (iflte 0 0.1 2 0) (- (iflte 0 0.1 2 0) (* 0.01 0.01))) (look-for-obstacle (* (look-for-obstacle 0.01) (iflte 0.1 0.1 0.01 0)))))))
