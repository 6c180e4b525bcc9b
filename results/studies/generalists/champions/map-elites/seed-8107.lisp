; map-elites seed 8107: champion chosen on validation (checkpoint 40)
(abs (iflte (look-for-obstacle 0.01) 0.1 (+ (+ (iflte 2 0 0.5 0.01) (+ 0.5 0.01)) (+ 0.5 0.01)) (+ (turn (abs 0.01)) (abs (iflte (turn (look-for-obstacle 2)) 0.1 (- 0 0.01) (+ (look-for-obstacle 0.1) (- (- (iflte 2 0 0.5 0.01) (look-for-obstacle 0.01)) 0.01)))))))
