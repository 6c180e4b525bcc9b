;; critter 18108, epoch 18
(* (turn (look-for-obstacle (abs (look-for-obstacle 2)))) (iflte (iflte (+ 0.1 2) (% 0 2) 0.5 (abs 0)) (- 0.5 0.5) (abs (* 0.01 0)) (- (look-for-obstacle (turn 0.01)) (- 0.01 0.5))))
