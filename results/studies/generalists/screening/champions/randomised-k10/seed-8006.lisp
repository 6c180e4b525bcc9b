; randomised-k10 seed 8006: champion chosen on validation (checkpoint 40)
(iflte (iflte 0.1 2 (look-for-obstacle 0.01) 0.5) (turn (iflte (look-for-obstacle 2) (iflte 0.01 0 0.01 0.5) (* 0.5 0.01) (- 0.5 2))) 0.1 (abs 0.1))
