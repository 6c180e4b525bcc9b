;; critter 5056, epoch 6
(* (turn (look-for-obstacle (abs (look-for-obstacle 2)))) (iflte (iflte (+ 0.1 2) (% 0 2) 0.5 (abs 0)) (* (- 2 0.1) (% 2 0.01)) (- (% 0.1 0.5) (turn 0.01)) (- (look-for-obstacle (turn 0.01)) (- 0.01 0.5))))
