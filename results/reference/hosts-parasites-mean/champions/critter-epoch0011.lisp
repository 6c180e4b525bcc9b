;; critter 10437, epoch 11
(- (iflte (* (* (+ 0.01 0.5) (% 0.01 0.01)) (* (* 0.1 0.5) (look-for-obstacle 0.01))) (+ (% (* 0 0.5) (abs (+ 2 0.5))) (* (+ 2 0.1) (abs 2))) (look-for-obstacle (% 2 2)) (turn (turn (- 0.1 0.01)))) (abs (turn (- (turn 0) (* (look-for-obstacle (+ 2 0.01)) (* (* (iflte (* 0 0.5) (abs 0) 0.1 0.5) (look-for-obstacle 0.01)) (look-for-obstacle 0.01)))))))
