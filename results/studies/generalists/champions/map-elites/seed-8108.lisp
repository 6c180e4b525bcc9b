; map-elites seed 8108: champion chosen on validation (checkpoint 40)
(- (iflte (look-for-obstacle (% 0.01 0)) (look-for-obstacle (look-for-obstacle (abs (iflte (look-for-obstacle 2) 0.01 0.1 0.1)))) (turn (* (look-for-obstacle 0.5) 0.01)) (turn (- 2 (+ 2 (look-for-obstacle (abs (iflte 0.5 0.01 0.1 0.1))))))) (look-for-obstacle (abs (* (% (% 0.01 0) 0) 0))))
