;; critter 5389, epoch 12
(* (* (turn (look-for-obstacle (look-for-obstacle (turn (iflte 2 0.01 2 0))))) (- 0 (turn 0.01))) (iflte (- (abs (* 0.01 0)) (look-for-obstacle (+ 0.1 2))) (* (iflte 0.5 2 0.1 0) (% 2 0.01)) (- (iflte 0.1 2 0.5 0) (- 0.01 0.5)) (- (% 0.01 0.1) (- 0.01 0.5))))
