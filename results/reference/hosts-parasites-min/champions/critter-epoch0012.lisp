;; critter 8301, epoch 12
(iflte (abs (look-for-obstacle 0.01)) (look-for-obstacle (turn (- 0 0.1))) (% (iflte 0.01 (look-for-obstacle 0) 0.1 (iflte (% 0.1 0.5) (% (turn 2) (abs 0.01)) (- 0.5 0.1) (- (turn (* 0.1 0.01)) 0.1))) 0) (% 0.5 (- 0 0.1)))
