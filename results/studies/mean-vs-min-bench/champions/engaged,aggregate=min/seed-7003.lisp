; engaged,aggregate=min seed 7003: validation-chosen champion
(+ (- 0 0.1) (turn (look-for-obstacle 2)))
