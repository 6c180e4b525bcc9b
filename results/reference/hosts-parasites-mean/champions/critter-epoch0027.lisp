;; critter 27590, epoch 27
(turn (* (+ (look-for-obstacle (* 0 2)) (* (abs (abs (+ (* (abs (+ (look-for-obstacle 0.01) (* 2 0.01))) (+ (abs (+ (look-for-obstacle 0) (look-for-obstacle 0))) (* 0.5 (turn (* (+ (look-for-obstacle 0.01) (* 2 0.01)) (% 0.01 0.1)))))) (% 0.01 2)))) 0.01)) (* (abs (- 0.5 0.1)) (+ (abs (* (abs (- (+ 0.1 0.1) 0.1)) 0.5)) (abs 0.01)))))
