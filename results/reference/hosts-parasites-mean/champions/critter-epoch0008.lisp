;; critter 3734, epoch 8
(* (- (% 0.01 0.01) (iflte 0 0.01 0 0.5)) (turn (* (+ (look-for-obstacle (* 0 2)) (* (abs (look-for-obstacle 0)) 0.5)) (look-for-obstacle 2))))
