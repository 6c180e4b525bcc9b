;; critter 15738, epoch 16
(* (turn (look-for-obstacle (abs (look-for-obstacle 2)))) (iflte (iflte (turn (iflte 2 0.01 2 0)) (- 0.01 0.5) 0.5 (abs 0)) (* (- 2 0.1) (iflte 0.5 (* (- 0.5 0.5) (% 2 0.01)) (- 0 (turn 0.01)) (- (iflte 0.01 0.01 0.1 0.01) (- 0.01 0.5)))) (- (turn 0.01) (turn 0.01)) (- (iflte 2 0.01 2 0) (- 0.01 0.5))))
