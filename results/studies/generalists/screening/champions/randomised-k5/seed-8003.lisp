; randomised-k5 seed 8003: champion chosen on validation (checkpoint 40)
(turn (look-for-obstacle (% (- (look-for-obstacle 0) (% 0 0)) (* 2 0.01))))
