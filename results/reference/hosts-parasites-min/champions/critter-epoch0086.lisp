;; critter 80282, epoch 86
(* (turn (* (turn (look-for-obstacle (* (iflte 0.01 0.1 0.1 0.1) 2))) (- (- 0 0.5) (look-for-obstacle (turn (- 0.01 0.5)))))) (- (- 0 0.5) (turn 0.01)))
