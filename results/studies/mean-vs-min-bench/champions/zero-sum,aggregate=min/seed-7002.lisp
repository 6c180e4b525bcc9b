; zero-sum,aggregate=min seed 7002: validation-chosen champion
(turn (- (abs (* 0.1 (- 0.1 0.5))) (look-for-obstacle 0.1)))
