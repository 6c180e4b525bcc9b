; map-elites seed 8116: champion chosen on validation (checkpoint 40)
(turn (* (iflte (- 0.1 (- (- 2 0.1) (- (+ 0 2) (- 0.1 0)))) (look-for-obstacle 0) (iflte 0.01 0 0 0.5) (- 0 0.01)) (% (iflte (% 0.01 2) 2 0.01 (+ 0 2)) (% 0.1 (+ 0 2)))))
