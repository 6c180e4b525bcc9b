;; critter 9174, epoch 10
(- (turn (% 0.01 2)) (abs (turn (- (turn 0) (* (look-for-obstacle (+ 2 0.01)) (* (* 0.1 0.5) (look-for-obstacle 0.01)))))))
