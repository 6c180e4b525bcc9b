;; critter 3604, epoch 6
(- (+ (* (iflte (% 0.01 0.5) (abs 0) (+ 0.01 0.5) (+ 0.1 0.5)) (look-for-obstacle 0)) 0.5) (abs (turn (- (turn 0) (* (look-for-obstacle (+ 2 0.01)) (* (iflte 0 (abs 0) 0.1 0.5) (look-for-obstacle 0.01)))))))
