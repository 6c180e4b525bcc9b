; coevolution seed 8118: champion chosen on validation (checkpoint 36)
(turn (iflte (- (* (* 0.1 0.5) (- 0 (look-for-obstacle 0))) (look-for-obstacle 0)) (- 0.5 (+ (look-for-obstacle 0) (look-for-obstacle (abs (iflte 0 0 0 0))))) (iflte 0 0 0 0) (% 2 (turn 0))))
