# A candidate closed on the object (static closure) with its contacts and metrics.
std_msgs/Header header
GraspCandidate candidate
# CLOSURE_OK, or why no grasp resulted.
uint8 CLOSURE_OK=0
uint8 CLOSURE_IN_COLLISION=1
uint8 CLOSURE_NO_CONTACT=2
uint8 CLOSURE_ERROR=3
uint8 closure_status
string message
# Contacts in header.frame_id.
Contact[] contacts
# Hand joints after closing.
sensor_msgs/JointState joints
QualityMetrics metrics
# What the closure tells beyond the metrics (graspq_core.closure.features: contacts per link kind,
# spread, height, approach against gravity, ...), name by name, for the success predictor.
string[] feature_names
float64[] feature_values
