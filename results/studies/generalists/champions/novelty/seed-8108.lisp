; novelty seed 8108: champion chosen on validation (checkpoint 32)
(- (iflte (look-for-obstacle (* (look-for-obstacle (% (look-for-obstacle (iflte (* 0 0.1) (iflte 2 0.1 2 0.1) (% 0.01 2) (iflte 0 0.1 2 2))) 2)) (turn (* (* (iflte 0.5 2 0.01 0.01) (- 0.01 0.1)) (look-for-obstacle (abs 0.5)))))) (look-for-obstacle (abs 0.5)) (% 0.1 2) (turn (- 0 0.5))) 2)
