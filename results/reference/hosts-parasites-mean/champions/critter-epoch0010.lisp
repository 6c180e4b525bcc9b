;; critter 10101, epoch 10
(turn (* (- 0.01 2) (* 0.1 (+ (abs (+ (* 0.1 (+ (abs (iflte (- 0.01 2) (+ 0.5 0.5) (% 0.01 2) (turn (look-for-obstacle (* 0 2))))) (abs 0.01))) (look-for-obstacle 0))) (abs 0.01)))))
