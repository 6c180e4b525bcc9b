;; critter 10000, epoch 11
(* (turn (iflte (turn (* 0.01 (turn (abs (look-for-obstacle 0))))) (* (% 0.5 0) (abs 2)) (* (abs 0.01) (+ (look-for-obstacle (look-for-obstacle 0.01)) 0.1)) (abs (+ 0.1 2)))) (% 0.01 0.01))
