; novelty seed 8107: champion chosen on validation (checkpoint 40)
(iflte (look-for-obstacle (abs (turn (* 0.1 0.01)))) (* (iflte 0.1 2 0.5 (% 0.01 0.01)) (% 0.01 0.01)) (iflte (- 0.5 0.01) (look-for-obstacle (% 0.01 0.01)) (* (iflte 0.1 0 0.5 (iflte 0.1 2 0.5 0.1)) (% 0.01 0.01)) (iflte (look-for-obstacle (% 0 0.5)) (look-for-obstacle 0.01) 0.1 (turn (- 0.1 0.5)))) (turn (- 0.1 0.5)))
