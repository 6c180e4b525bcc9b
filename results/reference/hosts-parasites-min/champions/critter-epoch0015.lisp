;; critter 8590, epoch 15
(iflte (abs (look-for-obstacle 0.01)) (look-for-obstacle (turn (- 0 0.1))) (% (iflte 0.01 (look-for-obstacle 0) 0.1 (iflte (* 2 0.01) (% (abs (- 0.1 0.1)) (abs 0.01)) (* 0.01 2) (turn 2))) (* 2 0.01)) (% 0.5 (- 0 0.1)))
