; randomised seed 8130: champion chosen on validation (checkpoint 40)
(turn (* (iflte (- 2 0.1) 0.1 (iflte 0.01 (% 0.01 2) 0.5 (iflte (look-for-obstacle 0.1) (- 0.01 0) 0 0.5)) (- 0 (% 0.5 (* 0.5 (+ 2 0.5))))) (iflte 2 (% 0.01 0.01) 0.5 (look-for-obstacle 0))))
