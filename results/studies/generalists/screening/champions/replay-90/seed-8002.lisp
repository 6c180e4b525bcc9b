; replay-90 seed 8002: champion chosen on validation (checkpoint 34)
(% (% (iflte (+ 0.01 0.5) (look-for-obstacle (iflte 0.01 (* (turn (* 0.01 (% (* 2 (* 0.1 0.01)) (iflte (+ 0.1 0.01) (look-for-obstacle 0.01) (turn (- 0.01 0.1)) (- 0.01 0.1))))) 2) 0 0.5)) (turn 0.1) 0.1) (abs 2)) (turn (* 2 0)))
