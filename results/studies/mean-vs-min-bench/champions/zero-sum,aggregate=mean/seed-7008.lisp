; zero-sum,aggregate=mean seed 7008: validation-chosen champion
(- 0 (% (% (- 0.5 0.5) (% 0.01 (iflte (abs (* 0.1 2)) (look-for-obstacle 0.01) (turn (- 0.5 2)) 0.01))) (- (look-for-obstacle (iflte 0 0.5 0.01 0.01)) 2)))
