;; critter 58509, epoch 68
(* (turn (iflte (turn (- (- 0 (look-for-obstacle 0.01)) (look-for-obstacle (abs 0.01)))) 0 (* (abs 0.01) (iflte (look-for-obstacle (look-for-obstacle (- (look-for-obstacle 2) (abs 0.01)))) 0 (look-for-obstacle (- (* 0 0) (abs (+ (- 0 (* (% 0.01 0.01) (* (* (abs 0.01) (abs (+ 0.1 2))) (+ (% 0.01 0.01) 0)))) 0.1)))) 0)) 0.1)) (* (abs 0.01) (* 2 0.01)))
