; map-elites seed 8112: champion chosen on validation (checkpoint 32)
(turn (- (% (+ (% (look-for-obstacle 0) (* 2 2)) (* 0.1 0)) (* 2 2)) (+ (look-for-obstacle (turn (* 0 0))) (turn (turn 0)))))
