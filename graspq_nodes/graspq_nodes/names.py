"""Topic, service and action names of the suite, relative to the node's namespace.

``graspq up`` (and the launch file) start every node in the namespace ``/graspq`` by default, so
these resolve to the ``/graspq/...`` names of the README; ``graspq up --namespace /other`` runs a
second suite beside the first. Remap a name with ``--ros-args -r object_pose:=/tracker/pose``.
"""

DEFAULT_NAMESPACE = '/graspq'

OBJECT_POSE = 'object_pose'
OBJECT_POSE_TRUE = 'sim/object_pose_true'
CANDIDATES = 'candidates'
EVALUATIONS = 'evaluations'
PREDICTIONS = 'predictions'
EXPERIMENTS = 'experiments'
EXPERIMENTS_EVALUATED = 'experiments/evaluated'
MARKERS = 'ranked_grasps/markers'

GENERATE_CANDIDATES = 'generate_candidates'
EVALUATE_GRASPS = 'evaluate_grasps'
PREDICT_GRASPS = 'predict_grasps'
RANK_GRASPS = 'rank_grasps'
EXECUTE_GRASP = 'execute_grasp'
TRY_VERDICT = 'try_verdict'
