; replay-90 seed 8001: champion chosen on validation (checkpoint 33)
(look-for-obstacle (+ (iflte (abs 0.5) (look-for-obstacle (iflte (iflte (% 0 0.5) (% 0.1 0.1) (- 0.1 2) (- 2 0.01)) (look-for-obstacle 0) (abs 0.01) (% 0 0.5))) (turn (iflte (abs 0) (abs 0.5) (- 0.1 2) (* 0.01 0.5))) (- (- (% (abs 2) (abs 0.5)) 2) (look-for-obstacle (abs 0)))) (% 0.01 (% 0.1 0.1))))
