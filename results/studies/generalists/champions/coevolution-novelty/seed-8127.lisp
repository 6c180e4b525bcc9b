; coevolution-novelty seed 8127: champion chosen on validation (checkpoint 36)
(- 2 (abs (turn (- (* (look-for-obstacle 2) (look-for-obstacle (+ 2 2))) (iflte 0.01 0.01 (iflte (iflte (% (look-for-obstacle 0.1) (- 0.1 0.5)) (+ (turn (* 0.1 0.01)) (iflte 0 2 0.01 0.01)) (- 0 0.1) 2) (- 2 (% 0.5 (look-for-obstacle 0.01))) (% (look-for-obstacle (% 2 2)) 2) 0.01) 0.01)))))
