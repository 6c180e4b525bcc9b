;; critter 45488, epoch 49
(* (* (turn (abs (* 0.01 (abs (look-for-obstacle 2))))) (turn 0.01)) (iflte (- 0.01 (look-for-obstacle 2)) (iflte 0.1 2 (look-for-obstacle (iflte 0.1 2 0.5 0)) 0) (- (iflte 0.1 2 0.5 0) (turn 0.01)) (* 0.01 (iflte (+ 0.1 2) (iflte (abs 0.5) (% 0 2) (abs 0.5) (% 2 0.01)) (abs 0.5) 0.01))))
