; zero-sum,aggregate=mean seed 7009: validation-chosen champion
(% (+ (% 0 0.5) (- 0 0.1)) (- (iflte 0.01 0.1 0 0.5) (turn (turn (* (* 2 0.1) (turn (- (iflte 0.01 0.01 0.01 0.5) (look-for-obstacle (* 0.01 (abs 2))))))))))
