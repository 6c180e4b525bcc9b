;; critter 372, epoch 1
(turn (+ (- (iflte 0.5 0.1 0.01 2) (iflte 0.1 0 0.5 2)) (abs (look-for-obstacle 0.01))))
