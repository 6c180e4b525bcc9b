;; critter 45584, epoch 52
(turn (% (* (look-for-obstacle (+ 2 0.01)) (* (+ 0 0.1) (look-for-obstacle 0.01))) (- (* (* (iflte (- (* (look-for-obstacle 0.01) (* (+ 0 0.1) (+ 2 0.1))) 0.5) (+ (look-for-obstacle 0.01) 0.01) 0.1 0.5) (look-for-obstacle 2)) (% 0.5 0.5)) (% 0.01 0.5))))
