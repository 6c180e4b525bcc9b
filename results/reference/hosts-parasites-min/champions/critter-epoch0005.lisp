;; critter 2331, epoch 5
(* (turn (look-for-obstacle (turn 0.01))) (iflte (iflte 0 0.5 0.1 0) (- (iflte 0.01 0 0 0.5) (* 0.5 2)) (- (iflte 0.1 2 0.5 0) (iflte 2 (% 0.1 0.5) 0.1 (+ 2 0.5))) (- (iflte 0 0.5 0.1 0) (- 0.01 0.5))))
