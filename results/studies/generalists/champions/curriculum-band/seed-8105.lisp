; curriculum-band seed 8105: champion chosen on validation (checkpoint 32)
(% (turn (abs (iflte 0.5 (look-for-obstacle 0.01) 0.5 0))) (iflte 0.5 (look-for-obstacle 2) 0.5 (iflte (% (* (iflte (abs (look-for-obstacle 0.01)) 2 0.5 0) 0.5) (turn (* (iflte 2 2 0.5 0) 0.01))) 0 (turn 0) (iflte 2 2 0.5 0))))
