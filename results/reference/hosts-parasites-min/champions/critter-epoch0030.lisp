;; critter 29907, epoch 30
(iflte (turn (- (- (turn 0.01) (turn (* 0.1 (look-for-obstacle (abs (abs (- 0 (* 0.5 (abs 2))))))))) (turn (* 0.1 (look-for-obstacle 0.1))))) 2 (% 0 0.5) (- (turn (turn 0.01)) (- 0.1 0.5)))
