;; critter 58693, epoch 62
(iflte (turn (- (- (turn (turn 0.01)) (abs (turn (% (% 0.01 0.5) (- (turn (abs (abs (- 0 (turn (turn 0.01)))))) 2))))) (* 0.1 (look-for-obstacle 0.1)))) 2 (% (abs 2) 0.5) (* (turn (- 0.1 0.5)) 2))
