; curriculum-replay seed 8116: champion chosen on validation (checkpoint 38)
(iflte (look-for-obstacle (abs 0.01)) (* (iflte 2 0 0.5 0.5) 0.5) (+ 0.01 (* 0.01 2)) (+ (turn (% (+ (look-for-obstacle (+ (- 0.5 0.5) (iflte 2 2 0 0.01))) (% (abs 0.1) (+ 0.5 0.5))) (- (* (% 0 0.5) 2) 0.01))) (% 0 0.5)))
