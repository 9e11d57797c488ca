# Default parameters of the graspq node suite (graspq up / launch/graspq.launch.py load this file).
# Units SI; frames named; see the README "ROS graph" section for topics and services.
# Keys are /**/NODE so that they apply in any namespace (graspq up --namespace, launch argument).
# Names of topics and services are relative to the node's namespace (/graspq by default).
# Caps and file policy: docs/reliability.md. Every parameter is read-only at run time except the
# success predictor's model.
/**:
  ros__parameters:
    data_dirs: ['']                     # folders hands, meshes and models may be loaded from
    fixed_frame: world                  # the one frame object poses may be given in
    workspace_min: [-2.0, -2.0, -1.0]   # m, in fixed_frame
    workspace_max: [2.0, 2.0, 2.0]
    request_timeout: 120.0              # s a request may work before it is stopped
/**/object_tracker:
  ros__parameters:
    rate_hz: 10.0
    frame_id: world
    object_id: bottle
    position: [0.5, 0.0, 0.3]          # m, static ground truth, only with ground_truth_topic: ''
    orientation: [0.0, 0.0, 0.0, 1.0]
    position_noise: 0.003               # m per axis (depth tracker, thesis 3.6)
    orientation_noise: 0.02             # rad per axis
    seed: 0
    ground_truth_topic: sim/object_pose_true
/**/candidate_generator:
  ros__parameters:
    max_candidates: 200
    max_candidates_limit: 2000          # cap: requests above it are refused
    publish: true
    sampler: table                      # table (hands above the table, pre-grasps sized to the object) or thesis
    table_clearance: 0.01               # m: with an object pose, drop hands reaching below the table
/**/metric_evaluator:
  ros__parameters:
    friction: 0.4
    max_candidates_limit: 2000
/**/success_predictor:
  ros__parameters:
    model: ''                            # '' = the model shipped with graspq_core
    max_evaluations_limit: 2000
/**/grasp_ranker:
  ros__parameters:
    in_process: false
    sampler: table                      # in-process mode only (the generator's own parameter otherwise)
    reachable_only: true               # only grasps the executor's arm can carry out at the object pose
    max_candidates: 200
    max_candidates_limit: 2000
    stage_timeout: 60.0
    pose_wait_s: 5.0                   # a request without a pose waits this long for the first tracked one
    generate_candidates_service: generate_candidates
    evaluate_grasps_service: evaluate_grasps
    predict_grasps_service: predict_grasps
/**/grasp_executor:
  ros__parameters:
    object_id: bottle
    hand: barrett
    bag_dir: bags/executor
    orientation_id: 0
    seed: 0
    pose_timeout: 5.0
    publish_rate_hz: 20.0
    max_tries_limit: 20
    backend: sim                        # 'ros': drive a robot's controllers (docs/real-robot.md)
# Optional (graspq up --backend ros starts it; or --with sim_driver): the simulated robot behind
# ros2_control-style topics. Its topics are absolute (the ros2_control names); its true object
# pose is sim/object_pose_true, which a grasp_executor with backend sim also publishes: run one of
# the two simulations per namespace.
/**/sim_driver:
  ros__parameters:
    object_id: bottle
    hand: barrett
    variant: light
    orientation_id: 0                   # stable pose place_object uses (may change at run time)
    control_rate_hz: 120.0              # ticks per driver second (2 physics steps of 1/240 s)
    real_time_factor: 1.0
    truth_rate_hz: 20.0
    publish_joint_states: true          # false: fault injection, no joint states
    joint_states_topic: /joint_states
    arm_command_topic: /arm_controller/joint_trajectory
    hand_command_topic: /hand_controller/joint_trajectory
    hand_forward_topic: /hand_controller/commands
    clock_topic: /clock
