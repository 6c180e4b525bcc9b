; randomised-k5 seed 8006: champion chosen on validation (checkpoint 40)
(iflte 0.01 (look-for-obstacle 2) (* (- (+ (abs 0.01) (iflte 0.1 0.1 0 (abs (* 0 0.1)))) (% (turn 0.01) (- (look-for-obstacle 0) (abs (abs (+ 2 0.5)))))) (abs (turn (look-for-obstacle (abs (+ (- 0.01 2) (look-for-obstacle 0.5))))))) (abs 0.01))
