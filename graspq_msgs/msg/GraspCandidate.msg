# A candidate grasp: where the hand goes and how it is shaped before closing.
string id
string object_id
string hand
# Pose of the hand base frame (+z = approach) in header.frame_id: the object frame ("object")
# or a world-fixed frame ("world", "base_link").
geometry_msgs/PoseStamped hand_pose
# Joint values of the preshape (thesis H_J, or the table sampler's pre-grasp), radians / metres.
sensor_msgs/JointState preshape
# Index into the hand's thesis preshapes; -1 (as 2^32 - 1) for any other preshape.
uint32 preshape_index
# Approach-ray parameters (thesis 3.4), in the object frame.
geometry_msgs/Point surface_point
geometry_msgs/Vector3 surface_normal
geometry_msgs/Vector3 approach_direction
# Angle between approach and surface normal (rad), standoff (m), roll about the approach (rad).
float64 alpha
float64 standoff
float64 roll
# The closure's approach to contact also stops this far (m) from the support the object rests
# on (the table); 0: only the object stops it.
float64 support_margin
