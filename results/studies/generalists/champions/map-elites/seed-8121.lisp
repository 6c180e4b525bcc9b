; map-elites seed 8121: champion chosen on validation (checkpoint 40)
(abs (look-for-obstacle (turn (look-for-obstacle (look-for-obstacle (+ 0 (- 0 (iflte 0.1 0.1 2 0.01))))))))
