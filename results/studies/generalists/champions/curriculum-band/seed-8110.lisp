; curriculum-band seed 8110: champion chosen on validation (checkpoint 40)
(abs (turn (iflte (% (look-for-obstacle (abs 0.1)) (iflte 0 0.01 0.5 (iflte 0 0.01 0.5 0.5))) (iflte 0 0.01 0.5 (look-for-obstacle 2)) (look-for-obstacle (% (+ (abs 0.01) (iflte 0.01 0.01 2 0.1)) 2)) (- 0 (look-for-obstacle 2)))))
