; randomised seed 8122: champion chosen on validation (checkpoint 40)
(iflte (* 0 0.1) (turn (look-for-obstacle (abs 2))) (look-for-obstacle (look-for-obstacle 0)) (* (look-for-obstacle 2) (look-for-obstacle 0.1)))
