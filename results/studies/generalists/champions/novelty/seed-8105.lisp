; novelty seed 8105: champion chosen on validation (checkpoint 40)
(- (turn (look-for-obstacle (* 0.01 0.01))) (- (look-for-obstacle (% (look-for-obstacle 2) (iflte (- 0.5 0.1) (abs 0.1) (turn 0.1) (- 0.1 0.5)))) (abs (abs 0.1))))
