;; critter 1879, epoch 9
(look-for-obstacle (+ 0 (turn (* (turn (iflte (turn (- 0 (look-for-obstacle (look-for-obstacle 0.5)))) (* (% 0.5 0.5) (abs 2)) (* (abs 0.01) (* 2 0.01)) (turn 0.01))) (% 0.01 0.01)))))
