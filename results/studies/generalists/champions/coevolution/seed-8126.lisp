; coevolution seed 8126: champion chosen on validation (checkpoint 40)
(iflte (look-for-obstacle (iflte 0 0.5 0.01 0)) 0.5 (look-for-obstacle (look-for-obstacle (turn (% (abs (look-for-obstacle (- 0 0.01))) (- (% 2 (abs 0.1)) 2))))) (turn (% 2 (% (look-for-obstacle (- 0.1 2)) (- 0.01 2)))))
