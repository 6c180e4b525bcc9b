; replay-90 seed 8009: champion chosen on validation (checkpoint 40)
(turn (- (turn (iflte (* 2 0) (abs 2) (iflte (look-for-obstacle (+ 0.01 0.1)) (look-for-obstacle 0) 0 (+ 0 (* (+ (* 0.01 0.5) 0.01) 0.5))) (look-for-obstacle 0))) (* (look-for-obstacle (% (abs (% 0.01 0.5)) (+ 0 (* (+ (% 0.1 0) 0.01) 0.5)))) (+ 0.01 0.1))))
