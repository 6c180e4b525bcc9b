; wall-follower-v0: the first hand-written reference (kept as it was; docs/benchmark.md measures both).
; wall follower (hand-written for the held-out suite), keeping a wall on its right:
; anything within about 4 ahead (look-for-obstacle >= 0.54 at 0, +-0.015, +-0.05 rev) -> turn left at the limit;
; front-right diagonal within about 3.4 -> left 0.03; right side nearer than 2 -> left 0.02;
; right side between 2 and about 6.8 -> right 0.03 (back toward the wall); nothing near on the right -> straight on.
(iflte 0.54 (look-for-obstacle 0) (turn 0.05)
 (iflte 0.54 (look-for-obstacle 0.015) (turn 0.05)
  (iflte 0.54 (look-for-obstacle -0.015) (turn 0.05)
   (iflte 0.54 (look-for-obstacle 0.05) (turn 0.05)
    (iflte 0.54 (look-for-obstacle -0.05) (turn 0.05)
     (iflte 0.6 (look-for-obstacle -0.125) (turn 0.03)
      (iflte 0.75 (look-for-obstacle -0.25) (turn 0.02)
       (iflte (look-for-obstacle -0.25) 0.3 (turn 0) (turn -0.03)))))))))
