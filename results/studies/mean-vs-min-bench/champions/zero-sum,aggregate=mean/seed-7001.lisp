; zero-sum,aggregate=mean seed 7001: validation-chosen champion
(turn (- (look-for-obstacle (- (- 0.1 0.1) 0.1)) (look-for-obstacle (+ 0.1 (abs (+ 0.1 (abs (iflte (abs (iflte (turn 0) (look-for-obstacle (look-for-obstacle (% 0.5 (* 0.01 0.1)))) 2 (* (look-for-obstacle 0.01) (iflte (iflte 0.5 0.1 0.1 0.01) (turn (iflte 0 0.01 0.5 0.01)) (- 0.5 0.01) (look-for-obstacle 0.1))))) 0.01 2 2))))))))
