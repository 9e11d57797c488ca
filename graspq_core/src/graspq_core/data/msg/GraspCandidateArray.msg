std_msgs/Header header
GraspCandidate[] candidates
