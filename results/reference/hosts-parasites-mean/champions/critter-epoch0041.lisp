;; critter 40157, epoch 41
(- (iflte (* (* (+ (+ 0.01 0.5) 0.5) (+ 0.5 0.5)) (look-for-obstacle (look-for-obstacle 0.01))) (+ (% (* 0 0.5) (iflte 0.1 0.1 0 2)) (turn (* 0.01 0.01))) (look-for-obstacle (% 2 2)) (turn (turn (- 0.1 0.01)))) (abs (turn (* (- 0.5 (look-for-obstacle 0.1)) (look-for-obstacle 0)))))
