# Schunk SDH, 7 DoF (docs/hands.md). Units: m, rad, N m, s.
name: sdh
title: Schunk SDH
urdf: hand.urdf
palm_offset: 0.0745        # mounting face -> palm surface (finger base plate), along +z
friction: 0.4
mimic:                     # one rotation axis turns fingers 1 and 2 in opposite senses
  f2_rot_joint: [knuckle_joint, 1.0]
# thesis H_J asks rotation 0, pi/4, pi/2, 3pi/4; the SDH axis stops at pi/2, so the same four steps
# are spread over its range (0, pi/6, pi/3, pi/2). Fingers: proximal opened to -75 deg (the widest
# opening of the SDH's own grip presets, parallel / centrical at p = 0), distal straight (0, the
# thesis's "others all-zero"). The earlier cylindrical-preset opening (-30 / +30 deg) put the
# fingertips 15.8 cm ahead of the palm: the contact approach stopped at a fingertip touch and the
# backed-off fingers closed in front of the object (62 % no contact on bottle / box / cylinder,
# REPORT of issue 12); all-zero leaves a 3 cm gap between thumb and fingers (no contact at all).
preshapes:
  - {knuckle_joint: 0.0, f1_prox_joint: -1.308997, f2_prox_joint: -1.308997, thumb_prox_joint: -1.308997,
     f1_dist_joint: 0.0, f2_dist_joint: 0.0, thumb_dist_joint: 0.0}
  - {knuckle_joint: 0.523599, f1_prox_joint: -1.308997, f2_prox_joint: -1.308997, thumb_prox_joint: -1.308997,
     f1_dist_joint: 0.0, f2_dist_joint: 0.0, thumb_dist_joint: 0.0}
  - {knuckle_joint: 1.047198, f1_prox_joint: -1.308997, f2_prox_joint: -1.308997, thumb_prox_joint: -1.308997,
     f1_dist_joint: 0.0, f2_dist_joint: 0.0, thumb_dist_joint: 0.0}
  - {knuckle_joint: 1.570796, f1_prox_joint: -1.308997, f2_prox_joint: -1.308997, thumb_prox_joint: -1.308997,
     f1_dist_joint: 0.0, f2_dist_joint: 0.0, thumb_dist_joint: 0.0}
open:                      # fully opened hand (fingers flat in the palm plane) used for area_max
  f1_prox_joint: -1.570796
  f2_prox_joint: -1.570796
  thumb_prox_joint: -1.570796
  f1_dist_joint: 0.0
  f2_dist_joint: 0.0
  thumb_dist_joint: 0.0
pregrasp:                  # the table sampler's pre-grasp shapes (candidates/pregrasp.py)
  flexion:                 # the proximal joints open the hand, the distal ones curl in as it narrows
    f1_prox_joint: 1.0
    f2_prox_joint: 1.0
    thumb_prox_joint: 1.0
    f1_dist_joint: 1.0
    f2_dist_joint: 1.0
    thumb_dist_joint: 1.0
  flexion_widest: {f1_dist_joint: 0.0, f2_dist_joint: 0.0, thumb_dist_joint: 0.0}  # straight
  flexion_range: [-1.308997, 0.2]   # the widest SDH preset opening (-75 deg) to tips crossing
  spreads:                 # the SDH's grips: parallel (0), centrical (60 deg), fingers opposed (90)
    opposed: {joints: {knuckle_joint: 0.0}, axis: [1, 0, 0], sides: [[thumb], [f1, f2]]}
    circle: {joints: {knuckle_joint: 1.047198}, axis: [1, 0, 0], sides: [[thumb], [f1, f2]]}
    T: {joints: {knuckle_joint: 1.570796}, axis: [0, 1, 0], sides: [[f2], [f1]]}
closing:
  rule: independent
  speed: 1.75              # rad/s (SDH grip maximum 100 deg/s)
  lag_tol: 0.025
  hold_torque: 20.0        # the rotation axis keeps its preshape (geared, not backdrivable)
  joints:                  # joint: torque threshold, N m (datasheet 2.1 proximal / 1.4 distal)
    f1_prox_joint: 2.1
    f1_dist_joint: 1.4
    f2_prox_joint: 2.1
    f2_dist_joint: 1.4
    thumb_prox_joint: 2.1
    thumb_dist_joint: 1.4
fingers:
  f1: {links: [f1_base, f1_prox, f1_dist], tip: [0.0, 0.0, 0.0665]}
  f2: {links: [f2_base, f2_prox, f2_dist], tip: [0.0, 0.0, 0.0665]}
  thumb: {links: [thumb_base, thumb_prox, thumb_dist], tip: [0.0, 0.0, 0.0665]}
constants:                 # recompute with `graspq hands constants sdh`
  area_max: 0.0474428
  volume_max: 0.0817364
