; randomised-k10 seed 8003: champion chosen on validation (checkpoint 40)
(turn (iflte (look-for-obstacle (look-for-obstacle 0)) (iflte (look-for-obstacle (iflte 0 (look-for-obstacle 0.01) 0.1 0.1)) (turn (turn 0)) (* (abs 0.01) (iflte 2 2 0 0.5)) (* 0.1 0.5)) (look-for-obstacle (- 2 0)) (- (look-for-obstacle 0.01) (look-for-obstacle 0.1))))
