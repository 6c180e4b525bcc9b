;; critter 50447, epoch 54
(* (turn (iflte (turn (- (* (abs 0.01) (% (* 2 0.01) 2)) (look-for-obstacle (- (* 0.01 (look-for-obstacle 0.01)) (* 2 0.01))))) (% (+ (- 0 (* (abs (% (* (* (abs 0.01) (abs 0.01)) (+ 2 (* 0 0))) 0.5)) (+ (- 0 2) (abs 0.01)))) 0.1) 0.5) (* (abs 0.01) (iflte 0.01 0 (- 0 (look-for-obstacle 0.01)) 0)) (turn 0.01))) (abs 0.01))
