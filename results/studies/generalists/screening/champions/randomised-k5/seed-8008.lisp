; randomised-k5 seed 8008: champion chosen on validation (checkpoint 40)
(- (look-for-obstacle (abs 0)) (turn (look-for-obstacle (iflte (- (look-for-obstacle (- 2 0.5)) (look-for-obstacle (% (% 0.01 (iflte 0.5 0 0.1 0.1)) 2))) (- (look-for-obstacle (+ (- (look-for-obstacle 2) (% 0 0)) (look-for-obstacle 0))) 0.5) (% 0 0.1) (turn 0)))))
