; map-elites seed 8129: champion chosen on validation (checkpoint 40)
(+ (+ 2 0.5) (turn (- (iflte (- 0.1 0.01) (* (iflte (- 0.1 0.01) (abs 0) (- 0.5 0.1) (- 0.01 0)) (abs (abs 0))) (- (iflte (look-for-obstacle 2) (abs 0) (- 0.5 0.1) (- 0.01 0)) 0.1) (- 0.01 0)) (iflte (- (- 0.5 0.1) 0.01) (look-for-obstacle 2) (- 0.5 0.1) (- 0.01 0)))))
