;; critter 73755, epoch 74
(* (turn (iflte (turn (- (- 0 (look-for-obstacle 0.01)) (look-for-obstacle (% 0.01 0.5)))) (% (+ (- 0 (* (abs 0.01) (+ (look-for-obstacle (* (+ 0.1 0.1) (- 0 (* (iflte 0.01 0 0.5 0) (+ (+ 0.5 0.5) (* 0 0)))))) (* 0 0)))) 0.1) 0.5) (* (abs 0.01) (iflte 0.01 0 0.5 (- 0 (look-for-obstacle (look-for-obstacle 0.01))))) (turn 0.01))) (% 0.01 0.01))
