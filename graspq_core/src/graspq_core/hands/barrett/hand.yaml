# BarrettHand BH8-282 (docs/hands.md). Units: m, rad, N m, s.
name: barrett
title: BarrettHand BH8-282
urdf: hand.urdf
palm_offset: 0.0784        # mounting face -> top of the palm plate collision box, along +z
friction: 0.4              # thesis mu; lateral friction of hand links and object in the closure
# F3 (centred, 23 mm wide) closes between F1 and F2 (their centres +-25 mm apart at spread 0): 2 mm
# of clearance on each side on the real hand, less than Bullet's contact margin, so the
# interleaving pairs do not collide (all other finger pairs do)
self_collision_exclude:
  - [f3_med, f1_med]
  - [f3_med, f2_med]
  - [f3_med, f1_dist]
  - [f3_med, f2_dist]
  - [f3_dist, f1_med]
  - [f3_dist, f2_med]
  - [f3_dist, f1_dist]
  - [f3_dist, f2_dist]
mimic:                     # follower: [leader, multiplier]; one spread motor turns both fingers
  f2_spread: [f1_spread, 1.0]
preshapes:                 # thesis H_J: spread 0, pi/4, pi/2, 3pi/4; flexion fully open
  - {f1_spread: 0.0}
  - {f1_spread: 0.785398}
  - {f1_spread: 1.570796}
  - {f1_spread: 2.356194}
open:                      # fully opened hand (fingers straight out) used for area_max
  f1_med_joint: 0.0
  f2_med_joint: 0.0
  f3_med_joint: 0.0
  f1_dist_joint: 0.0
  f2_dist_joint: 0.0
  f3_dist_joint: 0.0
pregrasp:                  # the table sampler's pre-grasp shapes (candidates/pregrasp.py)
  flexion:                 # rad per rad of flexion: the distal joints at 1/3, the breakaway coupling
    f1_med_joint: 1.0
    f2_med_joint: 1.0
    f3_med_joint: 1.0
    f1_dist_joint: 0.333333
    f2_dist_joint: 0.333333
    f3_dist_joint: 0.333333
  flexion_range: [0.0, 1.55]   # fingers straight out (29 cm between the tips) to tips meeting
  spreads:                 # GraspIt's Barrett preshapes (grasp_preshape.h): 0, 60 and 90 degrees
    opposed: {joints: {f1_spread: 0.0}, axis: [0, 1, 0], sides: [[f1, f2], [f3]]}
    circle: {joints: {f1_spread: 1.047198}, axis: [0, 1, 0], sides: [[f1, f2], [f3]]}
    T: {joints: {f1_spread: 1.570796}, axis: [1, 0, 0], sides: [[f1], [f2]]}
closing:
  rule: breakaway
  speed: 2.4               # proximal rad/s (about 1 s open -> closed)
  lag_tol: 0.025           # rad behind target = blocked
  hold_torque: 5.0         # spread joints keep their preshape (worm drive)
  fingers:
    - {name: f1, proximal: f1_med_joint, distal: f1_dist_joint, ratio: 0.333333, post_ratio: 1.333333,
       breakaway_torque: 1.0, distal_torque: 1.0, hold_torque: 10.0}
    - {name: f2, proximal: f2_med_joint, distal: f2_dist_joint, ratio: 0.333333, post_ratio: 1.333333,
       breakaway_torque: 1.0, distal_torque: 1.0, hold_torque: 10.0}
    - {name: f3, proximal: f3_med_joint, distal: f3_dist_joint, ratio: 0.333333, post_ratio: 1.333333,
       breakaway_torque: 1.0, distal_torque: 1.0, hold_torque: 10.0}
fingers:                   # links of each finger chain, base to tip; tip point in the last link
  f1: {links: [f1_prox, f1_med, f1_dist], tip: [0.052, 0.0, 0.0]}
  f2: {links: [f2_prox, f2_med, f2_dist], tip: [0.052, 0.0, 0.0]}
  f3: {links: [f3_med, f3_dist], tip: [0.052, 0.0, 0.0]}
constants:                 # recompute with `graspq hands constants barrett`
  area_max: 0.036332
  volume_max: 0.0346475
