# One point contact between a hand link and the object, in the frame of the enclosing message.
geometry_msgs/Point point
# Unit normal pointing INTO the object.
geometry_msgs/Vector3 normal
# Hand link that touches.
string link
# Names of the hand joints whose motion moves this contact (its kinematic chain).
string[] joints
# Normal force at the contact, N (0 when unknown, e.g. static closure).
float64 force
