; randomised seed 8109: champion chosen on validation (checkpoint 40)
(* (turn (* (- (+ 0.1 0) (look-for-obstacle 2)) (* (look-for-obstacle 0.01) (iflte (+ (+ 0.01 2) (look-for-obstacle (% (+ (- 0.01 0) (% 0 0.5)) 0.5))) 0.01 (abs 0.5) 2)))) (* (look-for-obstacle 2) (look-for-obstacle (abs (- (- (- 0.01 0) (* 0.5 0.1)) 0.5)))))
