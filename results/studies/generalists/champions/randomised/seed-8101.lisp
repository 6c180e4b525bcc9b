; randomised seed 8101: champion chosen on validation (checkpoint 38)
(% (turn (iflte 0.1 (look-for-obstacle 2) 0.1 (turn (iflte 0.1 (look-for-obstacle 2) 0.1 (turn 0))))) (+ 2 0))
