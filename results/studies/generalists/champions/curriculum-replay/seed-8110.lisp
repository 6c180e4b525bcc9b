; curriculum-replay seed 8110: champion chosen on validation (checkpoint 40)
(abs (turn (iflte (% (look-for-obstacle 0.01) (- (look-for-obstacle 0) 0.5)) (look-for-obstacle 0) (look-for-obstacle (turn (% (* 2 (% (abs 2) (abs 0.01))) (- 0.5 2)))) (- (% (abs 0.5) (abs 0.01)) (% (look-for-obstacle (look-for-obstacle (iflte 2 0 0 0.01))) (iflte 0 0.01 0.5 0.5))))))
