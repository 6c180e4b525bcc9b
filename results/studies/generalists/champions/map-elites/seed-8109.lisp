; map-elites seed 8109: champion chosen on validation (checkpoint 40)
(turn (look-for-obstacle 0))
