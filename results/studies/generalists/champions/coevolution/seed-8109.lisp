; coevolution seed 8109: champion chosen on validation (checkpoint 38)
(iflte (abs (- (- (- (look-for-obstacle 2) 0) (* (look-for-obstacle (- (- 0.01 0) (* 0.5 0.1))) 0.1)) 0.5)) (look-for-obstacle 0.01) (turn (- 0.1 0.5)) (abs (look-for-obstacle (turn (* (- (% 0 0.5) (* 2 (turn (- 0.01 0)))) (look-for-obstacle 0.1))))))
