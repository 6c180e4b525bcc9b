;; critter 1950, epoch 3
(* (turn (look-for-obstacle (+ 0.1 0))) (iflte (iflte (+ 0.1 2) (% 0 2) (abs 0.5) (- (- 2 0) 0)) (* (- 2 0.1) (% 2 0.01)) (- (iflte 0.1 2 0.5 0) (turn 0.01)) (- (iflte 0 0.5 0.1 0) (- 0.01 0.5))))
