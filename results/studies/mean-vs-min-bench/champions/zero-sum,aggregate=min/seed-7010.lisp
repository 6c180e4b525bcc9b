; zero-sum,aggregate=min seed 7010: validation-chosen champion
(turn (* (* (* (* 0.01 0.1) 0.5) (% 2 0.5)) (abs (turn (- 0.01 (iflte (look-for-obstacle 2) 0.5 (iflte 0.01 0.01 0.01 0.01) (look-for-obstacle (- 0.01 0))))))))
