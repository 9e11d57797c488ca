# Default parameters of the graspq node suite (graspq up / launch/graspq.launch.py load this file).
# Units SI; frames named; see the README "ROS graph" section for topics and services.
object_tracker:
  ros__parameters:
    rate_hz: 10.0
    frame_id: world
    object_id: bottle
    position: [0.5, 0.0, 0.3]          # m, static ground truth, only with ground_truth_topic: ''
    orientation: [0.0, 0.0, 0.0, 1.0]
    position_noise: 0.003               # m per axis (depth tracker, thesis 3.6)
    orientation_noise: 0.02             # rad per axis
    seed: 0
    ground_truth_topic: /graspq/sim/object_pose_true
candidate_generator:
  ros__parameters:
    max_candidates: 200
    publish: true
    table_clearance: 0.01               # m: with an object pose, drop hands reaching below the table
metric_evaluator:
  ros__parameters:
    friction: 0.4
success_predictor:
  ros__parameters:
    model: ''                            # '' = the model shipped with graspq_core
grasp_ranker:
  ros__parameters:
    in_process: false
    max_candidates: 200
    stage_timeout: 120.0
    generate_candidates_service: /graspq/generate_candidates
    evaluate_grasps_service: /graspq/evaluate_grasps
    predict_grasps_service: /graspq/predict_grasps
grasp_executor:
  ros__parameters:
    object_id: bottle
    hand: barrett
    bag_dir: bags/executor
    orientation_id: 0
    seed: 0
    pose_timeout: 5.0
    publish_rate_hz: 20.0
