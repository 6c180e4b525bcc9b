;; critter 53287, epoch 56
(* (turn (* (turn (look-for-obstacle (look-for-obstacle (turn (iflte 2 0.01 2 0))))) (- (- 0 0.5) (turn 0.01)))) (iflte (iflte (+ 0.1 2) 0 (iflte 0.5 2 0.1 0) (abs 0)) 0.5 (- 0 (turn 0.01)) (iflte (iflte (+ 0.1 2) 0 (iflte 2 0.01 2 0) (abs 0)) 0.5 (- 0 (turn 0.01)) (- (* (turn (* (- 0.1 (* 0.01 (abs (look-for-obstacle 2)))) 2)) 2) (abs 0.5)))))
