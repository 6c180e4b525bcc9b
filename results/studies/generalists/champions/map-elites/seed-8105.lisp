; map-elites seed 8105: champion chosen on validation (checkpoint 36)
(turn (+ (look-for-obstacle 2) (% (+ (* (look-for-obstacle (- (look-for-obstacle (+ 2 0.01)) 2)) (- (* (- 0.1 0.5) (look-for-obstacle 2)) 2)) (look-for-obstacle (look-for-obstacle 0))) (+ 2 0.01))))
