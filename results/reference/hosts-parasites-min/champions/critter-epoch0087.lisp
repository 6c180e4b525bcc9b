;; critter 82538, epoch 87
(iflte (turn (- (abs (turn (turn 0.01))) (turn (* 0.1 (look-for-obstacle 0.1))))) 2 (% (abs 2) 0.5) (* (abs (iflte (abs (turn (* 0.1 (- 0.1 0.5)))) (% (% 0.01 0.5) (- (turn (- 0.1 0.5)) 2)) (turn 0.1) (abs 2))) 2))
