# One entry of a RankGrasps answer.
uint32 rank
GraspEvaluation evaluation
GraspPrediction prediction
# The hand pose in the frame of the object pose used for ranking (world / base_link).
geometry_msgs/PoseStamped hand_pose
