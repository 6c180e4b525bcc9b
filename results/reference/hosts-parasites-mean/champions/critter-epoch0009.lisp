;; critter 3838, epoch 9
(turn (* (look-for-obstacle (* (+ 0.01 0.5) (* 0.01 0.1))) (* (abs (- 0.5 0.1)) (iflte (* (* (+ 0.01 0.5) (+ 0.5 0.5)) (look-for-obstacle (look-for-obstacle 0.01))) (+ (look-for-obstacle (+ (turn (abs (* 0 0.1))) (abs (* (* 0 0.5) (abs 2))))) (+ 2 0.5)) (look-for-obstacle (* (- 0 2) (% 0.5 0.5))) (turn (turn (% 0.01 2)))))))
