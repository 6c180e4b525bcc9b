;; critter 2729, epoch 5
(turn (* (look-for-obstacle (abs 0)) (* (abs (- 0.5 0.1)) (+ (abs (+ (look-for-obstacle 0) (look-for-obstacle 0))) (abs 0.01)))))
