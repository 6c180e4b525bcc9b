; straight runner: never turns; its steps on a course are the distance to the first wall ahead
(turn 0)
