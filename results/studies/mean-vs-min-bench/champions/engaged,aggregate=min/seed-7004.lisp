; engaged,aggregate=min seed 7004: validation-chosen champion
(look-for-obstacle (turn (- (look-for-obstacle (% (- (iflte 0.5 2 2 0.5) (iflte 0 0 0.01 0.01)) (look-for-obstacle (* 0.1 (- (* 0.01 2) 0.1))))) (iflte (look-for-obstacle 2) (iflte 0 0.01 0.1 0.01) (* 0 0.5) (iflte (look-for-obstacle 2) (iflte 0.1 (% 0 2) 0.5 0.1) (look-for-obstacle 0.1) (+ 2 0))))))
