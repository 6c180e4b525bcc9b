;; critter 90873, epoch 90
(turn (look-for-obstacle (abs (turn (- (- (turn (turn 0.01)) (abs (% (% 0.01 0.5) (- (+ (% (* 0.1 (look-for-obstacle 0.1)) (abs (- 0.5 2))) 0.5) 2)))) (turn (* 0.1 (look-for-obstacle 0.1))))))))
