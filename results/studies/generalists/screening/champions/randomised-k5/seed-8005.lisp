; randomised-k5 seed 8005: champion chosen on validation (checkpoint 40)
(- (turn (look-for-obstacle 2)) (% (% (look-for-obstacle 2) 2) (% (- 0.1 (% 0.1 0.1)) (+ (look-for-obstacle (abs 2)) (abs (abs (* 0 0)))))))
