# One executed try of a candidate (thesis 5.5.1: "experimental grasp").
std_msgs/Header header
string try_id
string candidate_id
# Cluster: same candidate, gravity vector and object variant. Group: same candidate.
string cluster_id
string group_id
uint32 try_index
string object_id
string variant
string hand
float64 object_mass
float64 object_volume
uint32 orientation_id
# Unit gravity direction expressed in the object frame.
geometry_msgs/Vector3 gravity
geometry_msgs/PoseStamped estimated_object_pose
geometry_msgs/PoseStamped true_object_pose
# Hand base pose actually reached at the grasp (world frame).
geometry_msgs/PoseStamped hand_pose
# Hand joints at closure.
sensor_msgs/JointState joints
# Contacts at closure, in the object frame.
Contact[] contacts
# Metrics re-computed on the contacts at closure.
QualityMetrics metrics
GraspOutcome score
# Reason code (docs/protocol.md), e.g. ok, ik_failed, collision_on_approach, dropped_on_hold.
string reason
ProtocolStep last_step
# Height reached in the lift (m) and time the object stayed held in the hold step (s).
float64 lift_height
float64 hold_time
