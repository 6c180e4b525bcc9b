; novelty seed 8123: champion chosen on validation (checkpoint 40)
(turn (% (turn (* (iflte (- 0.5 0) (look-for-obstacle 0.01) (abs (+ (* (- 0 2) (look-for-obstacle 0.1)) (- (% (look-for-obstacle (% (look-for-obstacle 0.01) (* 0.01 0.1))) (* 0.01 0.1)) (+ 0.01 0.01)))) (* (look-for-obstacle 0.01) (- 0 0.01))) (- 0 0.01))) (+ 2 0.1)))
