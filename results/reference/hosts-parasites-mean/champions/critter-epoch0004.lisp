;; critter 3508, epoch 4
(* (turn (iflte (turn (- 0 (look-for-obstacle (look-for-obstacle 0.5)))) (* (% 0.5 (turn (- 0 (look-for-obstacle (look-for-obstacle 0.5))))) (abs 2)) (* (abs 0.01) (turn (iflte (turn (- 0 (look-for-obstacle (look-for-obstacle 0.5)))) (* (% 0.5 0.5) (abs 2)) (* (abs 0.01) (* 2 0.01)) (abs 0.01)))) (abs (+ 0.1 2)))) (% 0.01 0.01))
