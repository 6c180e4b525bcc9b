;; critter 1210, epoch 4
(+ (abs 0.1) (* (turn (look-for-obstacle 2)) (% (+ 0 2) (iflte 2 0.1 0.01 0))))
