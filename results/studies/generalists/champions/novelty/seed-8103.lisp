; novelty seed 8103: champion chosen on validation (checkpoint 40)
(turn (look-for-obstacle (look-for-obstacle 0.01)))
