# graspq four-finger hand in the manner of the Schunk SAH / DLR Hand II (docs/hands.md).
# Units: m, rad, N m, s. [U] = not from a published source (a modelling choice).
name: sah
title: Four-finger hand after the Schunk SAH (DLR Hand II dimensions)
urdf: hand.urdf
palm_offset: 0.04          # back of the palm (base frame) -> palm surface along +z [U palm thickness]
friction: 0.4
mimic:                     # distal geared 1:1 to the medial (DLR Hand II data sheet)
  index_dist_joint: [index_med_joint, 1.0]
  middle_dist_joint: [middle_med_joint, 1.0]
  ring_dist_joint: [ring_med_joint, 1.0]
  thumb_dist_joint: [thumb_med_joint, 1.0]
# H_J for this hand (a choice, thesis 3.4 leaves it per hand): the thumb opposed (pi/2) or half
# opposed (pi/4), the fingers together or spread 15 deg outwards, pre-flexed 0.3 rad at the
# proximal; the thumb straight (pre-flexed, it leans over the palm centre and blocks the object).
# The opposed thumb is extended to its proximal limit (-55 deg, DLR Hand II data sheet): straight
# up it stood 15.5 cm out of the palm, touched first on the approach and left the object ahead of
# every finger (21 of 24 no-contact closures on the bottle, REPORT of issue 12).
preshapes:
  - {thumb_opp_joint: 1.570796, thumb_prox_joint: -0.959931, thumb_med_joint: 0.0,
     index_prox_joint: 0.3, middle_prox_joint: 0.3, ring_prox_joint: 0.3}
  - {thumb_opp_joint: 1.570796, thumb_prox_joint: -0.959931, thumb_med_joint: 0.0,
     index_prox_joint: 0.3, middle_prox_joint: 0.3, ring_prox_joint: 0.3,
     index_abd_joint: -0.261799, ring_abd_joint: 0.261799}
  - {thumb_opp_joint: 0.785398, thumb_prox_joint: 0.0, thumb_med_joint: 0.0,
     index_prox_joint: 0.3, middle_prox_joint: 0.3, ring_prox_joint: 0.3}
  - {thumb_opp_joint: 0.785398, thumb_prox_joint: 0.0, thumb_med_joint: 0.0,
     index_prox_joint: 0.3, middle_prox_joint: 0.3, ring_prox_joint: 0.3,
     index_abd_joint: -0.261799, ring_abd_joint: 0.261799}
open:                      # fully opened hand (every finger straight) used for area_max
  index_prox_joint: 0.0
  index_med_joint: 0.0
  index_dist_joint: 0.0
  middle_prox_joint: 0.0
  middle_med_joint: 0.0
  middle_dist_joint: 0.0
  ring_prox_joint: 0.0
  ring_med_joint: 0.0
  ring_dist_joint: 0.0
  thumb_prox_joint: 0.0
  thumb_med_joint: 0.0
  thumb_dist_joint: 0.0
closing:
  rule: coupled
  speed: 2.0               # rad/s; the hardware does 360 deg/s, slower here so the quasi-static closure resolves contacts [U]
  lag_tol: 0.05              # the light coupled distal links lag ~0.035 rad in the first step as the proximal starts
  hold_torque: 10.0        # opposition and abduction keep their preshape
  motors:                  # joint: [ratio, torque N m]; torques = 30 N tip force x lever of the stretched finger (derived)
    - {name: index_prox, joints: {index_prox_joint: [1.0, 4.6]}}
    - {name: index_med, joints: {index_med_joint: [1.0, 2.4], index_dist_joint: [1.0, 1.2]}}
    - {name: middle_prox, joints: {middle_prox_joint: [1.0, 4.6]}}
    - {name: middle_med, joints: {middle_med_joint: [1.0, 2.4], middle_dist_joint: [1.0, 1.2]}}
    - {name: ring_prox, joints: {ring_prox_joint: [1.0, 4.6]}}
    - {name: ring_med, joints: {ring_med_joint: [1.0, 2.4], ring_dist_joint: [1.0, 1.2]}}
    - {name: thumb_prox, joints: {thumb_prox_joint: [1.0, 4.6]}}
    - {name: thumb_med, joints: {thumb_med_joint: [1.0, 2.4], thumb_dist_joint: [1.0, 1.2]}}
fingers:
  index: {links: [index_knuckle, index_prox, index_med, index_dist], tip: [0.04, 0.0, 0.0]}
  middle: {links: [middle_knuckle, middle_prox, middle_med, middle_dist], tip: [0.04, 0.0, 0.0]}
  ring: {links: [ring_knuckle, ring_prox, ring_med, ring_dist], tip: [0.04, 0.0, 0.0]}
  thumb: {links: [thumb_base, thumb_knuckle, thumb_prox, thumb_med, thumb_dist], tip: [0.04, 0.0, 0.0]}
parameters:                # design parameters for `graspq hands sweep` (hands/variants.py)
  thumb_cmc_deg:            # fixed turn of the thumb base about the palm normal (thesis 6.5 CMC orientation)
    default: 0
    unit: deg
    range: [-60, 90]
    edits:
      - {joint: thumb_opp_joint, field: rpy, index: 2, scale: 0.0174532925}
  thumb_twist_deg:          # fixed twist of the thumb about its own axis (its flexion plane; cf. the thesis MCP orientation)
    default: 0
    unit: deg
    range: [-90, 90]
    edits:
      - {joint: thumb_abd_joint, field: rpy, index: 0, offset: -1.5707963, scale: 0.0174532925}
  finger_spacing:           # distance between neighbouring finger bases
    default: 0.038
    unit: m
    range: [0.026, 0.06]
    edits:
      - {joint: index_abd_joint, field: xyz, index: 0, scale: 1.0}
      - {joint: ring_abd_joint, field: xyz, index: 0, scale: -1.0}
  proximal_length:          # length of the proximal phalanx of every finger and the thumb
    default: 0.075
    unit: m
    range: [0.04, 0.12]
    edits:
      - {joint: index_med_joint, field: xyz, index: 0, scale: 1.0}
      - {link: index_prox, field: box, index: 0, scale: 1.0}
      - {link: index_prox, field: xyz, index: 0, scale: 0.5}
      - {link: index_prox, element: inertial, field: xyz, index: 0, scale: 0.5}
      - {joint: middle_med_joint, field: xyz, index: 0, scale: 1.0}
      - {link: middle_prox, field: box, index: 0, scale: 1.0}
      - {link: middle_prox, field: xyz, index: 0, scale: 0.5}
      - {link: middle_prox, element: inertial, field: xyz, index: 0, scale: 0.5}
      - {joint: ring_med_joint, field: xyz, index: 0, scale: 1.0}
      - {link: ring_prox, field: box, index: 0, scale: 1.0}
      - {link: ring_prox, field: xyz, index: 0, scale: 0.5}
      - {link: ring_prox, element: inertial, field: xyz, index: 0, scale: 0.5}
      - {joint: thumb_med_joint, field: xyz, index: 0, scale: 1.0}
      - {link: thumb_prox, field: box, index: 0, scale: 1.0}
      - {link: thumb_prox, field: xyz, index: 0, scale: 0.5}
      - {link: thumb_prox, element: inertial, field: xyz, index: 0, scale: 0.5}
constants:                 # recompute with `graspq hands constants sah --write`
  area_max: 0.0199198
  volume_max: 0.131113
