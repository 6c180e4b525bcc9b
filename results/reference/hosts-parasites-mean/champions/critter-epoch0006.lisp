;; critter 6845, epoch 6
(* (turn (iflte (turn (- (iflte (* (- (- 0 2) (look-for-obstacle 0.5)) (look-for-obstacle (look-for-obstacle 0.01))) (look-for-obstacle 0) (look-for-obstacle (* (- 0 2) (% 0.5 0.5))) (turn (turn (% (iflte 0.01 0 0.5 0) 2)))) (look-for-obstacle (- (look-for-obstacle 2) (abs 0.01))))) (% 0.01 0.5) (* (abs 0.01) (* 2 0.01)) (turn 0.01))) (look-for-obstacle 0))
