; randomised-k5 seed 8009: champion chosen on validation (checkpoint 40)
(* 0.1 (+ (look-for-obstacle (turn (look-for-obstacle 2))) (iflte 0.01 (% (* 0.5 0.01) 0) (+ 0 (iflte 0.5 0 0.01 0.1)) (look-for-obstacle 0))))
