; source: results/reference/bilat-repeat-1/best.txt (the committed champion of experiments/bilat-repeat-1.toml, evolved on the 40 x 40 Bilateral)
(abs (- (turn (- (look-for-obstacle (- 0 (- 2 (- 0 (abs (- (look-for-obstacle (look-for-obstacle (look-for-obstacle 2))) (- (look-for-obstacle 2) (% 0.01 0.5)))))))) (* 0.01 0.5))) (- (look-for-obstacle (look-for-obstacle 2)) (% 0.01 0.5))))
