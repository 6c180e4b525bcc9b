; randomised seed 8120: champion chosen on validation (checkpoint 40)
(* (abs (% (turn (look-for-obstacle (% 0.1 0.01))) (% (iflte (- (abs (- (% (% (iflte 0 0.01 2 2) (turn 0)) (look-for-obstacle 0)) 2)) (abs (+ 0.1 2))) (* 0.5 0.5) (look-for-obstacle 0.01) (iflte 0 0.01 0.5 0.1)) 0.5))) (abs (look-for-obstacle 2)))
