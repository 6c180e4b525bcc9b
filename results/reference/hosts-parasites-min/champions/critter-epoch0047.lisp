;; critter 46157, epoch 47
(* (* (turn (abs (* 0.01 (abs (look-for-obstacle 2))))) (turn 0.01)) (iflte (- 0.01 (look-for-obstacle 2)) (iflte 0.1 2 (look-for-obstacle (iflte 0.1 2 0.5 0)) 0) (- (iflte 0.1 2 0.5 0) (turn (look-for-obstacle (look-for-obstacle (turn (iflte 2 0.01 2 0)))))) (* 0.01 0.1)))
