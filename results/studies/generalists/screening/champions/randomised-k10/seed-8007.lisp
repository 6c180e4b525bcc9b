; randomised-k10 seed 8007: champion chosen on validation (checkpoint 40)
(+ (look-for-obstacle (+ (- (* 0.01 0.01) (look-for-obstacle 0)) (turn (look-for-obstacle (look-for-obstacle (look-for-obstacle (iflte 2 0.01 0.5 0.01))))))) (look-for-obstacle (% 0.1 (* (abs (look-for-obstacle 0)) (- (abs 0.01) (+ 0 0))))))
