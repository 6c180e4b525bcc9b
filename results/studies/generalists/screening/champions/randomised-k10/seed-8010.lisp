; randomised-k10 seed 8010: champion chosen on validation (checkpoint 40)
(- (abs (% (turn (look-for-obstacle 2)) (- (look-for-obstacle 0) (abs 2)))) 0.01)
