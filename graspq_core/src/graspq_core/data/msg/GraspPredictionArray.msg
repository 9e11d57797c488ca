std_msgs/Header header
GraspPrediction[] predictions
