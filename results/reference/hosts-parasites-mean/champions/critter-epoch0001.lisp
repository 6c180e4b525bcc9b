;; critter 1174, epoch 1
(* (turn (- 0 (look-for-obstacle 0.01))) 0)
