; novelty seed 8124: champion chosen on validation (checkpoint 40)
(turn (- (look-for-obstacle 0) (iflte 0.5 (look-for-obstacle (% (- 2 2) 0.1)) (* 0 0.01) (look-for-obstacle (look-for-obstacle 0.01)))))
