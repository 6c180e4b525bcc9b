; novelty seed 8125: champion chosen on validation (checkpoint 40)
(abs (- (* (* (look-for-obstacle 0.01) (* 0.1 0)) (turn (look-for-obstacle (% 2 (look-for-obstacle 0))))) (* (% 2 0.01) (- (* 2 0.1) (% (look-for-obstacle (* (+ (look-for-obstacle 2) (look-for-obstacle 0.1)) 2)) (abs 0.1))))))
