; coevolution-novelty seed 8117: champion chosen on validation (checkpoint 33)
(look-for-obstacle (look-for-obstacle (* (look-for-obstacle 0.1) (look-for-obstacle (iflte (iflte 0.1 (turn (* (iflte (look-for-obstacle 2) 0.01 (look-for-obstacle 0.1) 0.1) (- (* 0.5 0.01) 0.1))) 0.5 (turn 0.01)) (turn (* (look-for-obstacle 0.01) (- 0.01 0.1))) 0.5 (turn 0.01))))))
