# graspq parallel-jaw gripper: two independent prismatic jaws, 0-0.085 m opening. Units: m, N, s.
name: parallel_jaw
title: Parallel-jaw gripper (0.085 m)
urdf: hand.urdf
palm_offset: 0.05
friction: 0.4
preshapes:                 # fully open
  - {left_finger_joint: 0.0, right_finger_joint: 0.0}
open:
  left_finger_joint: 0.0
  right_finger_joint: 0.0
closing:
  rule: independent        # each jaw closes on its own (thesis 3.2: PR2 fingers made independent)
  speed: 0.1               # m/s per jaw
  lag_tol: 0.002           # m
  hold_torque: 40.0
  joints:                  # jaw: force threshold, N
    left_finger_joint: 40.0
    right_finger_joint: 40.0
fingers:                   # two tip points per pad (the pad's inner corners at its tip)
  left: {links: [left_finger], tip: [[0.0, 0.011, 0.055], [0.0, -0.011, 0.055]]}
  right: {links: [right_finger], tip: [[0.0, 0.011, 0.055], [0.0, -0.011, 0.055]]}
constants:                 # recompute with `graspq hands constants parallel_jaw`
  area_max: 0.00187
  volume_max: 0.00187014
