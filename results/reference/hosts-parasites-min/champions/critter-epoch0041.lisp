;; critter 28339, epoch 41
(iflte (abs (look-for-obstacle 0.01)) (look-for-obstacle (turn (- 0 0.1))) (- (- (% 2 0.01) (- 0.01 (% 0 2))) 0.1) (% 0.5 (turn (* 0.1 0.01))))
