std_msgs/Header header
GraspEvaluation[] evaluations
