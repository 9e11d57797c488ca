# The ten grasp quality metrics (thesis Table 2.2). NaN = undefined for this grasp.
float64 qa1
float64 qa2
float64 qa3
float64 qb1
float64 qb2
float64 qb3
float64 qc1
float64 qc2
float64 qd1
float64 qd2
# Normalised values (thesis eq. 4.1, thresholds named by normalization_id).
float64 qa1_normalized
float64 qa2_normalized
float64 qa3_normalized
float64 qb1_normalized
float64 qb2_normalized
float64 qb3_normalized
float64 qc1_normalized
float64 qc2_normalized
float64 qd1_normalized
float64 qd2_normalized
string normalization_id
# Origin strictly inside the convex hull of the primitive wrenches.
bool force_closure
