; wall follower (rewritten for the benchmark, docs/benchmark.md; the first one is wall-follower-v0):
; keeps clear of walls, follows corridors by centring between them, and turns towards the more
; open side when a wall comes up ahead. Looks in revolutions from the heading; a look's value
; (1 - d/15)^2 is 0.896 at d = 0.8, 0.859 at 1.1 and 0.444 at 5.
; 1. guards: anything within 0.8 at 90 degrees, or within 1.1 at 54 degrees, on one side -> turn
;    0.05 the other way (a wall's end or a post beside the critter);
; 2. nothing within 5 straight ahead -> centre: turn 0.2 x (right look - left look) at 36 degrees;
; 3. a wall ahead -> to the side whose nearer look (29 or 65 degrees) is farther: at 0.074 (two
;    calls, 0.05 + 0.024: 0.05 + 0.025 rounds above the 0.075 whiplash limit) if the wide look is
;    the more open one, else at 0.03.
(iflte 0.896 (look-for-obstacle 0.25) (turn -0.05)
 (iflte 0.896 (look-for-obstacle -0.25) (turn 0.05)
  (iflte 0.859 (look-for-obstacle 0.15) (turn -0.05)
   (iflte 0.859 (look-for-obstacle -0.15) (turn 0.05)
    (iflte (look-for-obstacle 0) 0.444
     (turn (* 0.2 (- (look-for-obstacle -0.1) (look-for-obstacle 0.1))))
     (iflte (iflte (look-for-obstacle 0.08) (look-for-obstacle 0.18)
                   (look-for-obstacle 0.08) (look-for-obstacle 0.18))
            (iflte (look-for-obstacle -0.08) (look-for-obstacle -0.18)
                   (look-for-obstacle -0.08) (look-for-obstacle -0.18))
      (iflte (look-for-obstacle 0.18) (look-for-obstacle 0.08)
             (+ (turn 0.05) (turn 0.024)) (turn 0.03))
      (iflte (look-for-obstacle -0.18) (look-for-obstacle -0.08)
             (+ (turn -0.05) (turn -0.024)) (turn -0.03))))))))
