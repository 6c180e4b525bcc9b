;; critter 93830, epoch 99
(iflte (turn (look-for-obstacle (abs 0.01))) 2 (* (+ (% (* 0.1 (look-for-obstacle 0.1)) (abs (- 0.5 2))) 0.5) 2) (* (abs (turn 2)) (abs (iflte (* (turn (turn (abs (* 0.1 (% (abs 2) (abs (- 0.5 2))))))) (turn (turn 0.01))) (- (look-for-obstacle 0.1) 2) (% (- (abs 2) (abs (abs (- 0 (turn (turn 0.01)))))) (look-for-obstacle (turn 2))) (abs 2)))))
