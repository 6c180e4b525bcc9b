; randomised seed 8115: champion chosen on validation (checkpoint 38)
(look-for-obstacle (* (+ (+ 2 0.5) (- 0 0.01)) (% 0.01 (turn (look-for-obstacle 0)))))
