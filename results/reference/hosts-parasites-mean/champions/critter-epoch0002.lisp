;; critter 2972, epoch 2
(iflte (* (abs (- 0.5 0.1)) (+ (+ 0 0.1) (* 0.5 0.5))) (abs (look-for-obstacle 2)) (turn (look-for-obstacle 2)) (+ (% 0.01 0.1) (look-for-obstacle (+ 0 (iflte 0.01 0 0.5 (iflte 0.1 0 0 0.1))))))
