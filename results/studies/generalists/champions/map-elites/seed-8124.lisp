; map-elites seed 8124: champion chosen on validation (checkpoint 40)
(iflte (look-for-obstacle (- 0.01 0.5)) (* (+ (abs 2) (+ 0.01 0.1)) (% 0.5 (% 0.5 2))) (* (% (% 0.1 0.01) (iflte 2 0.1 0.5 0.5)) (turn (look-for-obstacle 0))) (+ (turn (look-for-obstacle 0)) (* (- 0.01 0.5) (* (look-for-obstacle 0.01) (% 0.5 (% 0.5 2))))))
