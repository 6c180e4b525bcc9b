; map-elites seed 8113: champion chosen on validation (checkpoint 40)
(look-for-obstacle (+ (turn (look-for-obstacle 0)) (- (% (turn (* (- 0 0.1) (* (- 0 0.1) (look-for-obstacle 0.1)))) (turn (* (look-for-obstacle 0) (* (- 0 0.1) (look-for-obstacle 0.1))))) (turn (* (- 0 0.1) (look-for-obstacle 0.1))))))
