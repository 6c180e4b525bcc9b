;; critter 58000, epoch 61
(iflte (turn (- (- (turn (turn 0.01)) (abs (turn (% (% 0.01 0.5) (- (turn (abs (abs (- 0 (turn (turn 0.01)))))) 2))))) (* 0.1 (look-for-obstacle 0.1)))) 2 (% (abs 2) 0.5) (* (abs (iflte (* (turn (turn (abs 0.01))) (* 0.1 (turn (* 0.1 (look-for-obstacle 0.1))))) (turn 2) (% (- (- 0.5 2) (abs (turn 2))) (look-for-obstacle (abs 2))) (abs 2))) 2))
