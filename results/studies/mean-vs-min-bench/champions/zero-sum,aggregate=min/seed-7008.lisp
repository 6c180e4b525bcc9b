; zero-sum,aggregate=min seed 7008: validation-chosen champion
(+ (turn (+ (- 0.1 0.01) (+ (- (* (abs 0.01) (turn 0.01)) (- (iflte 2 0.01 2 0.5) (% 2 0))) 0.01))) (- (abs 0.01) (+ 0.01 2)))
