; map-elites seed 8123: champion chosen on validation (checkpoint 40)
(abs (* (+ 0 (- (% 0 0.01) (* (look-for-obstacle (abs 0.01)) (abs 0.01)))) (turn (- (- (look-for-obstacle (- (% 0 0.01) (look-for-obstacle 2))) 0) (look-for-obstacle 0)))))
