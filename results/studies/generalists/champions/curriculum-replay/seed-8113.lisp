; curriculum-replay seed 8113: champion chosen on validation (checkpoint 32)
(turn (* (+ 0.1 0.01) (* (look-for-obstacle 0.01) (- (iflte 0.5 0 (- (* 0.5 (* (abs (abs (look-for-obstacle 0.01))) (- (iflte 0.1 2 0 (turn (look-for-obstacle (+ (turn (* (iflte 0.5 0 0.5 0.1) (turn (look-for-obstacle 0.01)))) (+ 0.1 0.01))))) 0.5))) (look-for-obstacle 0)) 0.1) 0.5))))
