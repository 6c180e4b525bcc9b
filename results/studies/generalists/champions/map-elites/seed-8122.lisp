; map-elites seed 8122: champion chosen on validation (checkpoint 40)
(* (look-for-obstacle 2) (- (abs (iflte (abs (% 2 0.1)) (abs 0) (look-for-obstacle (abs (abs 0))) (abs 0.01))) (turn (iflte (+ 0 0.1) (look-for-obstacle 2) (- 0.5 (% (look-for-obstacle 2) 0.1)) (abs (abs 0))))))
