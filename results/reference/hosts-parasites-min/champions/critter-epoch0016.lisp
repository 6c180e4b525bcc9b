;; critter 11111, epoch 16
(% (- 0 (* (look-for-obstacle (iflte 0.01 0.5 0.1 0.5)) 0.01)) (- (- (turn (abs (* (+ 0 (abs (+ 0.5 0))) 0.01))) (- (% (iflte 0.1 2 0.5 0) (* 0 0.1)) (iflte 2 0.5 0.1 0))) (turn (* (abs 0.01) 2))))
