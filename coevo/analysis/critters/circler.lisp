; circler: turns left at the limit every step (the clamp makes 2 into 0.05); scores 0.25 wherever it survives
(turn 2)
