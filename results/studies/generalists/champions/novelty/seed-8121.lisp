; novelty seed 8121: champion chosen on validation (checkpoint 32)
(look-for-obstacle (iflte (look-for-obstacle (* 0.01 0)) (look-for-obstacle 0.5) (abs 2) (look-for-obstacle (turn (- 0.5 (look-for-obstacle 0.1))))))
