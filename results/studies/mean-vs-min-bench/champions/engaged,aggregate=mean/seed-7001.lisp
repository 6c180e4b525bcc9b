; engaged,aggregate=mean seed 7001: validation-chosen champion
(iflte (iflte 0.5 0.01 2 0) (+ 0 (turn (* (- (% 0.01 0.5) (look-for-obstacle 0.1)) (iflte (* (- (- (iflte (iflte (* 2 0.5) 0.01 2 2) 0 0 0.1) 0) (look-for-obstacle (iflte 0.01 0 0 (* 0 0.5)))) 0.5) 0.01 2 (look-for-obstacle 0.01))))) 0.01 0)
