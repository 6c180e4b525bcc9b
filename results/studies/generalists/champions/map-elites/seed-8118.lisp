; map-elites seed 8118: champion chosen on validation (checkpoint 40)
(turn (iflte (% (iflte 0.1 2 0.5 (abs (turn (+ 0.01 2)))) (+ 0.01 2)) (look-for-obstacle 2) 2 (turn (iflte (% (iflte 0.1 2 0.5 (abs (iflte (% (iflte 0.1 2 0.5 (abs (turn (look-for-obstacle (abs (abs 0.5)))))) (+ 0.01 2)) (look-for-obstacle 2) 2 (abs 0)))) (+ 0.01 2)) (look-for-obstacle 2) 2 (abs 0)))))
