; curriculum-band seed 8129: champion chosen on validation (checkpoint 40)
(- (abs (+ 0.1 0.5)) (turn (* (+ (abs (* (abs (+ 2 0.5)) 0.1)) (* (* (look-for-obstacle (% 0.1 2)) (+ (look-for-obstacle (abs (* (turn 0) 0.1))) (* 0.5 2))) (- (turn 0) 0.5))) (look-for-obstacle 0))))
