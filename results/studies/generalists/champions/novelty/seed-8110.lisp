; novelty seed 8110: champion chosen on validation (checkpoint 40)
(turn (iflte (* 0.01 0.5) (- (abs 0) (look-for-obstacle 0.1)) (look-for-obstacle (abs (iflte (abs 0.1) 0 (look-for-obstacle (% (look-for-obstacle 2) (iflte 0 0.01 0.5 0.5))) (+ 0.01 2)))) (iflte (* (look-for-obstacle 2) (look-for-obstacle (% 0.01 2))) (abs (look-for-obstacle 0.5)) (abs 0) (look-for-obstacle (abs 2)))))
