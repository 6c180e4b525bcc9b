; curriculum-replay seed 8106: champion chosen on validation (checkpoint 35)
(turn (- (* (% 0.5 0.01) (- (* (- (% 0.01 0.5) (iflte 0.5 0.5 0.1 0.5)) 0.01) (look-for-obstacle (turn (% 0.01 (look-for-obstacle 0.01)))))) (look-for-obstacle (* (look-for-obstacle (iflte 2 0.5 2 (iflte 0.5 0.5 0.1 0.5))) (iflte 0.1 0.1 0 2)))))
