; zero-sum,aggregate=mean seed 7003: validation-chosen champion
(turn (% (* (* (look-for-obstacle (iflte 2 0.01 0 0.01)) (iflte 2 0.01 0 0.01)) (- (look-for-obstacle (abs 0.01)) (- 0.01 0.1))) (* (- (- 0.01 2) (+ 0 (- (* 0.01 0.1) (- 0.01 0.1)))) (+ (% 0.1 2) (turn 0)))))
