# Score of one executed try: UNKNOWN = Not valid (the try could not be carried out).
uint8 UNKNOWN=0
uint8 SUCCESS=1
uint8 FAIL=2
uint8 value
