; randomised seed 8113: champion chosen on validation (checkpoint 40)
(look-for-obstacle (+ (turn (* (- 0.01 0.1) (look-for-obstacle 0))) (- (% (look-for-obstacle 0.01) (abs 0.1)) (- (look-for-obstacle (* 0.1 0.1)) (look-for-obstacle (look-for-obstacle 0.01))))))
