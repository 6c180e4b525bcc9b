; randomised seed 8108: champion chosen on validation (checkpoint 40)
(look-for-obstacle (turn (look-for-obstacle (iflte (* 0 0.1) (- 2 0.1) (% 0.01 (+ 0 (iflte 0.5 0.01 0.01 0.01))) (- 0.5 0.01)))))
