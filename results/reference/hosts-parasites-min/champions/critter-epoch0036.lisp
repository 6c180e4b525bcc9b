;; critter 28470, epoch 36
(iflte (% (iflte 0.01 (look-for-obstacle 0) 0.1 (iflte (* 2 0.01) (- 2 0) (* 0.01 2) (turn 2))) 0) (look-for-obstacle (turn (- 0 0.1))) 0.1 (% 0.5 (turn (* 0.1 0.01))))
