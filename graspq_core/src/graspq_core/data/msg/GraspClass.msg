# Robust / Fragile / Futile scale (thesis 5.6): all tries succeed / tries disagree / all fail.
uint8 UNLABELED=0
uint8 ROBUST=1
uint8 FRAGILE=2
uint8 FUTILE=3
uint8 value
