; engaged,aggregate=min seed 7008: validation-chosen champion
(iflte 0.1 (turn (* (* (abs (+ (% (abs (turn 0.01)) (+ 0.5 (look-for-obstacle 0.01))) (look-for-obstacle (look-for-obstacle 0.1)))) (look-for-obstacle (turn (look-for-obstacle 0.1)))) (iflte 0.01 0.5 0.1 (% (- 0.5 0.5) (look-for-obstacle 2))))) 2 (- 2 0.5))
