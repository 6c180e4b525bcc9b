; randomised seed 8127: champion chosen on validation (checkpoint 40)
(turn (look-for-obstacle (* (iflte 2 0.5 0 0.1) (- 0 0.01))))
