# graspq execution world and protocol defaults (docs/execution.md explains every choice).
# Units: m, rad, s, kg, N.
physics:
  timestep: 0.004166666666666667   # 1/240 s, pybullet's default (BURG-toolkit: "should not be changed light-heartedly")
  solver_iterations: 100           # BURG-toolkit's 100; at 30, contacts sank 1.6 mm (p90 4.9) and ejected light objects (docs/fidelity.md)
  solver_residual_threshold: 1.0e-7  # m/s, the solver stops early below this constraint velocity error (pybullet's default)
  gravity: 9.81
  compensate_robot_gravity: true   # gravity on the object only (docs/execution.md)
friction:                          # pybullet multiplies the two bodies' coefficients: the values
  hand_object: 0.5                 # here are the *pair* coefficients (docs/execution.md)
  table_object: 0.5                # plastic on wood (GraspIt 0.4 / 0.3 static / kinetic, rounded up)
  spinning: 0.003                  # m, pair torsional friction (torque <= this x normal force): soft pads,
  rolling: 0.0                     # mu 0.5 x ~6 mm patch; without it a pinch turns about its contact line
closure:                           # the one closing model: the static closure and step 5 of the protocol
  approach: contact                # from behind the candidate along its approach to the first touch, back by its standoff (OpenRAVE's grasper); 'pose': as given
  retreat: 0.25                    # m behind the candidate pose where the contact approach starts
  penetration_tol: 0.0005          # m: a start pose deeper than this into the object or the table is in collision
  merge_radius: 0.003              # m: a link's contact points closer than this merge; 3 mm keeps a finger's line contact (1 cm made it one point)
  contact_regions: false           # true: also read each touching link's whole contact patch, not only Bullet's one manifold point (closure/regions.py, docs/force-closure.md); off: its extra force closures held less often (SDH canonical test 11/14)
  region_tol: 0.0002               # m: link surface points at most this farther out than its deepest point form its region (GraspIt's contact threshold, 0.2 mm)
  settle_steps: 12                 # steps simulated after every motor stalled
  speed_scale: 1.0                 # closing speed x the hand's closing.speed (the datasheet speed)
table:
  size: [0.60, 1.00]               # x (away from the arm), y; metres
  height: 0.30                     # table top above the floor
  center_xy: [0.60, 0.0]           # the table's centre; the arm base is at the world origin
object:
  xy: [0.50, 0.0]                  # where the object's centre of mass rests on the table
  yaw: 0.0                         # extra rotation about the world z axis of every stable pose
mount:                             # hand base frame = lbr_iiwa_link_7 * (0, 0, flange + adapter) * Rz(yaw)
  flange: 0.045                    # iiwa14 media flange thickness beyond link 7
  adapter: 0.015                   # ISO plate adapter (unknown on the real robot, 0.01-0.02)
  yaw: 0.0
  max_force: 2000.0                # N, strength of the fixed constraint holding the hand there
arm:
  initial_joints: [0.0, -0.35, 0.0, -1.75, 0.0, 1.05, 0.0]   # "top left" above the table (step 1)
  arm_update_steps: 4              # the kinematic arm's joints are updated every this many steps
  ik_iterations: 60                # refinement rounds of calculateInverseKinematics
  ik_position_tolerance: 0.004     # reach check: hand base within 4 mm ...
  ik_orientation_tolerance: 0.035  # ... and 2 degrees of its target
  reach_tolerance: 0.01            # dynamic motions: hand base within 1 cm of the goal at the end
  noise_position: 0.002            # positioning noise of the arm, per axis (std)
  noise_orientation: 0.01          # rad, per axis of a rotation vector (std)
  cartesian_speed: 0.15            # m/s along straight lines (approach, lift, place)
  waypoint_spacing: 0.01           # m between IK waypoints of a straight line
tracking:                          # perception noise (graspq_core.tracking.TrackingNoise)
  position_std: 0.003
  orientation_std: 0.02
protocol:
  pregrasp_distance: 0.08          # back from the grasp pose along the approach axis
  approach_speed: 0.08             # m/s from pre-grasp to grasp
  lift_height: 0.15                # small / medium objects
  lift_height_large: 0.25          # size_class 'large'
  hold_time: 3.0
  place_margin: 0.02               # place at the grasp pose + this in z
  open_time: 0.5
  retreat_distance: 0.05           # back along the approach after opening, before returning
  close_max_time: 2.0              # cap of one closing, simulated seconds
  rest_time: 3.0                   # s, at most, for a stable pose to come to rest in the simulation
  settle_time: 0.25                # the object settles on the table before the try starts
  moved_position: 0.01             # the object moved before closing: more than this ...
  moved_angle: 0.15                # ... or this (rad) -> Not valid
  held_min_rise: 0.5               # after the lift the object rose by at least this share of it
  contact_distance: 0.002          # hand and object closer than this count as touching
  select_clearance: 0.01           # campaigns pick candidates this far clear of the table
  record_rate: 10.0                # Hz, time series of a try (poses, joints) for the bag
  disturbance:                     # optional step after the hold (off: the thesis's ten steps)
    enabled: false
    force_factor: 1.0              # force = this x m g along +-x, +-y, +-z of the world in turn (GraspDataGen
                                   # tugs 1 m g in 5 directions, 0.5 s each; DexGraspNet turns gravity 6 ways)
    duration: 0.5                  # s per direction
