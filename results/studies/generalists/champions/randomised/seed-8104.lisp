; randomised seed 8104: champion chosen on validation (checkpoint 34)
(- (iflte (look-for-obstacle 0.01) (abs 0.1) (+ (- 0.1 (- 0 0.1)) 0.01) (turn 0.5)) (look-for-obstacle (* 0.01 0.1)))
