; map-elites seed 8128: champion chosen on validation (checkpoint 40)
(turn (iflte (abs (iflte (look-for-obstacle 0.5) (iflte 0.01 0.1 2 2) (look-for-obstacle 0.1) 2)) (- (abs (- 0.01 2)) (+ (+ 0.1 0) (+ 2 0.01))) (turn (- (iflte 0.5 2 0.1 0.1) (look-for-obstacle 0.1))) (% (look-for-obstacle 2) (- 0.01 2))))
