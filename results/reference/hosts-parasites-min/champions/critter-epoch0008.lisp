;; critter 8668, epoch 8
(- (- (turn (abs 0.01)) (- (abs 0.5) (iflte 2 0.5 0.1 0))) (turn (- (turn (* (turn 0.01) (* 0.1 (+ 2 0)))) (- (% (iflte 0.1 2 0.5 0) (iflte 2 0.1 2 0.1)) (iflte 2 0.5 0.1 0)))))
