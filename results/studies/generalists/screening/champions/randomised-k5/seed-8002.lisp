; randomised-k5 seed 8002: champion chosen on validation (checkpoint 40)
(look-for-obstacle (% (* (* (look-for-obstacle 0) (% 0.5 0.5)) (turn (look-for-obstacle 0))) (% (iflte (turn 0) (+ 0.01 0.1) (- 0.5 0.5) (turn (look-for-obstacle 0))) (- (abs 0.01) (abs 0.01)))))
