# One of the ten steps of the lift protocol (thesis 5.5.2), or NONE before the first.
uint8 NONE=0
uint8 INITIAL_POSE=1
uint8 ESTIMATE_POSE=2
uint8 CHECK_FEASIBLE=3
uint8 APPROACH=4
uint8 CLOSE=5
uint8 LIFT=6
uint8 HOLD=7
uint8 PLACE=8
uint8 OPEN=9
uint8 RETURN=10
# optional, between HOLD and PLACE: forces along six directions (protocol.disturbance)
uint8 DISTURB=11
uint8 value
