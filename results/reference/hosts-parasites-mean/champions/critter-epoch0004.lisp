;; critter 3596, epoch 4
(* 0.5 (turn (* (+ (look-for-obstacle (* 0 2)) (* (- 0 (* 0.1 0.5)) 0.01)) (% 0.01 0.1))))
