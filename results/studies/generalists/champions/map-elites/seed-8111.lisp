; map-elites seed 8111: champion chosen on validation (checkpoint 40)
(% (% 0 0.01) (% (turn (* 0.1 (% (turn (look-for-obstacle 0)) (abs (- 0 2))))) (abs (look-for-obstacle 0))))
