;; critter 26746, epoch 30
(* (* (turn (abs (* 0.01 (abs (look-for-obstacle 2))))) (turn 0.01)) (iflte (- 0.01 (look-for-obstacle 2)) (iflte 0.1 2 0.5 0) (* (iflte 0.5 2 0.1 0) (% 2 (turn (abs (* 0.01 (abs (look-for-obstacle 2))))))) (look-for-obstacle (% (turn (* (turn (look-for-obstacle (look-for-obstacle (turn (- (iflte 0.1 2 0.5 0) (turn 0.01)))))) (abs 0.5))) 2))))
