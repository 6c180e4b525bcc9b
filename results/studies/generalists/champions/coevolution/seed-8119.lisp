; coevolution seed 8119: champion chosen on validation (checkpoint 35)
(turn (* (look-for-obstacle 0.01) (- (look-for-obstacle (iflte 0.1 (abs (look-for-obstacle 0.01)) 0.5 (abs (iflte 0 (* (look-for-obstacle 0.5) (look-for-obstacle 2)) (look-for-obstacle 2) 0.01)))) (* (look-for-obstacle (iflte (- 0.01 0.5) 0.01 (+ 0 0.01) 2)) 2))))
