; engaged,aggregate=mean seed 7009: validation-chosen champion
(* 2 (iflte (look-for-obstacle 0.01) (- 0.5 0.1) (- (look-for-obstacle 2) (- 0.1 (look-for-obstacle 0.1))) (turn (- 2 (look-for-obstacle 2)))))
