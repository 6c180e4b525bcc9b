;; critter 1441, epoch 8
(iflte (abs (* (look-for-obstacle 0.01) (iflte 2 0 0 2))) (+ (turn (look-for-obstacle 0)) 2) (* (+ 0 0.1) (* 2 0.01)) (* (% (* 2 0.01) 2) (+ (- 0.01 2) (% 0.1 0.01))))
