;; critter 9999, epoch 13
(- (- (turn (abs (* (+ 0 (abs (+ 0.5 0))) 0.01))) (- (% (iflte 0.1 2 0.5 0) (* 0 0.1)) (iflte 2 0.5 0.1 0))) (turn (* (abs 0.01) 2)))
