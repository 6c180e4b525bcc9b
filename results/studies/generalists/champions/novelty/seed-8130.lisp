; novelty seed 8130: champion chosen on validation (checkpoint 40)
(abs (- (turn (* (% (* (* 2 0.01) (* 0.01 0.1)) (iflte 0.1 (look-for-obstacle 0) 0.01 (turn 2))) (* 2 (look-for-obstacle (* (% 0.01 0.01) (% 0.5 0.5)))))) (iflte (turn (- 0.01 0.01)) (iflte (- 0.01 2) (turn (- (iflte 0.1 0.1 0.01 0) (* 2 0.5))) (+ 0.1 0.01) (* 0.1 0.5)) (% (% 0.01 0.5) 0) (% 0 (% 2 0)))))
