;; critter 1580, epoch 6
(* (turn (look-for-obstacle (turn 0.01))) (iflte (iflte (+ 0.1 2) (% 0 2) (abs 0.5) (abs 0)) (* (- 2 0.1) (% 2 0.01)) (- (iflte 0.1 2 0.5 0) (abs (abs 0.5))) (- (iflte 0 0.5 0.1 0) (- 0.01 0.5))))
