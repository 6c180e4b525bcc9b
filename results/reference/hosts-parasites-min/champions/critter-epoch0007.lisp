;; critter 1621, epoch 7
(* (+ (iflte (abs (look-for-obstacle 0.01)) (abs 0) (iflte 2 0.5 0.1 0) (iflte 0.01 0 2 0.1)) (turn (* 2 0.01))) (abs (turn (- 0 (* 0.5 (abs 2))))))
