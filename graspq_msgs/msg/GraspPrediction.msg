# Predicted outcome of a candidate.
string candidate_id
GraspClass grasp_class
# Class probabilities (sum to 1).
float64 p_robust
float64 p_fragile
float64 p_futile
# Probability that a single try succeeds.
float64 success_probability
# The model's own continuous score, for ordering grasps of equal (calibrated) probability.
float64 ranking_score
string model_id
