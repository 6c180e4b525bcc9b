; map-elites seed 8104: champion chosen on validation (checkpoint 40)
(- 0 (% (* 0.01 0.1) (turn (look-for-obstacle (* 0.01 0.1)))))
