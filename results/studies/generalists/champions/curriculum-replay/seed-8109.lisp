; curriculum-replay seed 8109: champion chosen on validation (checkpoint 32)
(abs (+ (turn (* 0.01 (* 2 0.1))) (- (- 0.01 0.01) (turn (turn (* (abs (* (iflte (turn 0) (look-for-obstacle (look-for-obstacle 0.01)) 0.1 (iflte (- 0.1 0.5) (+ (* 2 0.1) (- 0.1 0.5)) (+ 0.1 2) (* 0 (* 0.1 0.5)))) 0.5)) (look-for-obstacle (* 0.01 (* (look-for-obstacle (- (abs (+ 0.1 2)) 0.5)) 2)))))))))
