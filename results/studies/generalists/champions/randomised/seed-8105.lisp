; randomised seed 8105: champion chosen on validation (checkpoint 40)
(% (look-for-obstacle (% (look-for-obstacle (% (look-for-obstacle (iflte 2 0.5 (* (look-for-obstacle 0) (iflte 0.5 2 0.5 0)) 2)) (- (- 0 0) (abs 2)))) (- (- 0 0) (abs 2)))) (turn (* (+ 0.01 (look-for-obstacle 0)) (abs 0.1))))
