; map-elites seed 8127: champion chosen on validation (checkpoint 40)
(turn (* (look-for-obstacle 0) (look-for-obstacle (turn (- (abs (* 0 0.01)) (abs (look-for-obstacle (look-for-obstacle 0.01))))))))
