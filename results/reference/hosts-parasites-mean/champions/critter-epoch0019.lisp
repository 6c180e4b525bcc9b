;; critter 9949, epoch 19
(turn (% (* (look-for-obstacle (% 0.01 0.5)) (* (iflte 0 (abs 0) 0.1 0.5) (look-for-obstacle 0.01))) (- (* (- (* 0 0.5) 2) (% 0.5 0.5)) (* (look-for-obstacle 0.01) (iflte (% 0.01 0.5) 0 (- 0 0.01) (+ 0.1 (look-for-obstacle (% 2 2))))))))
