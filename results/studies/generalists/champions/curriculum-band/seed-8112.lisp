; curriculum-band seed 8112: champion chosen on validation (checkpoint 39)
(iflte (look-for-obstacle 2) (* 2 0.1) (abs (% (* 0.01 (turn (- (* (* 0.5 0.1) 0.1) 0.01))) (look-for-obstacle 2))) (% (abs (- 2 0.5)) (% (abs (abs (iflte 0 0.1 0.1 0))) (* 0.1 (turn (look-for-obstacle 2))))))
