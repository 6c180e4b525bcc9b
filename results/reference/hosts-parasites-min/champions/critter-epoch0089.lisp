;; critter 88931, epoch 89
(iflte (turn (- (- (turn (turn 0.01)) (abs (- 0.5 (abs (* 0.1 (% (look-for-obstacle (abs (- 0.5 2))) (- 0 0.01))))))) 0.01)) 2 (* (% (abs 2) 0.5) 2) (* (abs (turn (abs (- 0.5 2)))) (abs (abs (look-for-obstacle 0.1)))))
