; zero-sum,aggregate=min seed 7001: validation-chosen champion
(* (- (- 0 0.1) (- (- 0 0.1) (+ 0.1 0.5))) (turn (% (turn (% (% (- (* 0.1 0.5) 0.1) (turn 0.01)) (turn 0.01))) (% 2 0.5))))
