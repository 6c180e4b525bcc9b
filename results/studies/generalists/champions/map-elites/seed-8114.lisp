; map-elites seed 8114: champion chosen on validation (checkpoint 32)
(iflte (* (- 0.5 (- (look-for-obstacle (% 0.1 0.01)) (iflte 0.01 0.1 0.01 2))) (turn (* 0.01 0.1))) (+ (+ 0.01 0) (+ 0.1 (* (iflte 0.5 (look-for-obstacle (abs 0.01)) (turn (- 0.01 2)) (iflte 0.5 (look-for-obstacle (abs 0.01)) (turn (- 0.01 2)) (% (% 0 0.5) 0.01))) 2))) (* (- 0.5 0.01) (+ 0.5 (+ 0.01 0))) (turn 0.01))
