;; critter 7933, epoch 9
(iflte (abs (look-for-obstacle 0.01)) (look-for-obstacle (turn (- 0 0.1))) (% (iflte 0.01 (look-for-obstacle 0) 0.1 (iflte (* 2 0.01) (% (turn 2) (abs 0.01)) (* 0.01 2) (- 0 0.01))) 0) (% 0.5 (- 0 0.1)))
