; randomised-k5 seed 8004: champion chosen on validation (checkpoint 40)
(abs (% (abs (turn (look-for-obstacle (+ 2 0)))) (- 0 (+ (+ 0 (% (look-for-obstacle 0.01) (% 0.1 2))) (+ 0.1 0.5)))))
