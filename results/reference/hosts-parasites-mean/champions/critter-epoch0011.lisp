;; critter 11651, epoch 11
(turn (* (- 0.01 2) (* (* (abs (- 0.5 0.1)) (+ 0.01 (* 0.5 0.5))) (+ (abs (* (+ (look-for-obstacle (* 0 (+ (* 0.1 (+ (+ (look-for-obstacle (* (- 0 2) (% 0.5 0.5))) (abs 0.01)) (abs 0.01))) (look-for-obstacle (- 0 0.1))))) (* 2 0.01)) (look-for-obstacle 2))) (abs 0.01)))))
