;; critter 34093, epoch 36
(* (* (turn (abs (* 0.01 (look-for-obstacle 2)))) (turn (abs (look-for-obstacle 2)))) (iflte (iflte 0.01 0.01 0.1 0.01) (iflte 0.1 2 0.5 0) (* (iflte 0.5 2 0.1 0) (% 2 (turn (abs (* 0.01 (- 0.01 0.5)))))) (* (- 0.01 0.5) (% 2 (turn (abs (* 0.01 (abs (look-for-obstacle 2)))))))))
