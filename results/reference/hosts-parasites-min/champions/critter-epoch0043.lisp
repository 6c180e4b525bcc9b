;; critter 42617, epoch 43
(- (turn (turn 0.01)) (abs (turn (* 0.1 (% (look-for-obstacle (abs 0.01)) (abs (- 0.5 2)))))))
