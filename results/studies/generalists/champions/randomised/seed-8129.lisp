; randomised seed 8129: champion chosen on validation (checkpoint 40)
(+ (look-for-obstacle 0) (turn (- (iflte (iflte 2 0.1 (+ (look-for-obstacle (% 0.01 2)) 0.1) (look-for-obstacle 2)) 0.1 0 (look-for-obstacle 2)) (iflte (- 0.1 0.01) (turn (abs 0)) (iflte 2 (% 0.1 0) (abs 0) 2) (% (* 0 0) (iflte 0 0 0.5 0.5))))))
