; curriculum-replay seed 8129: champion chosen on validation (checkpoint 40)
(- (turn (% (* (- (% (look-for-obstacle (iflte (% 0 0.01) (% (+ 0.1 0.1) 0.01) (- (% 0.5 0) 0) (iflte 2 0.01 0.5 2))) 2) 0.01) 0.5) (+ 0 (iflte 0.1 0.1 2 0)))) (look-for-obstacle (- (look-for-obstacle 0.01) (* (+ 0.1 2) 0.1))))
