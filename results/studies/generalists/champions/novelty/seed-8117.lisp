; novelty seed 8117: champion chosen on validation (checkpoint 33)
(turn (- (look-for-obstacle (look-for-obstacle (- (look-for-obstacle 0.5) (- (look-for-obstacle (look-for-obstacle 0.5)) (* (iflte 0.01 0.5 (- (look-for-obstacle (iflte 0.01 2 0.01 0.5)) 2) (look-for-obstacle (+ (iflte (look-for-obstacle 0.01) 0.01 2 0) (turn 0.1)))) (look-for-obstacle (iflte 0.01 2 0.01 0.5))))))) (* 0.01 0.5)))
