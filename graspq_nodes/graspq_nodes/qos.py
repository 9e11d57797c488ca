"""The QoS profiles of the graspq graph, defined once (README "The ROS graph")."""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

#: Object poses (tracked and ground truth): reliable, volatile, keep last 5; compatible with
#: reliable and best-effort subscribers.
POSE = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE,
                  history=HistoryPolicy.KEEP_LAST, depth=5)
#: Latched sets (candidates, evaluations): a late subscriber still gets the last one.
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL, history=HistoryPolicy.KEEP_LAST)
#: Records (tries, re-evaluated tries, predictions): reliable, volatile, keep last 50.
RECORDS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE,
                     history=HistoryPolicy.KEEP_LAST, depth=50)
#: Markers for RViz / Foxglove: the ROS default (reliable, volatile, keep last 10).
MARKERS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE,
                     history=HistoryPolicy.KEEP_LAST, depth=10)
#: Everything else: the ROS default (reliable, volatile, keep last 10).
DEFAULT = MARKERS
#: Robot feedback the executor's ros backend reads (joint states at 100+ Hz, the tracked pose
#: while a try runs): best effort, keep last 10, like rclpy's sensor-data profile. Best effort
#: matches reliable publishers too; over a reliable connection one lost sample held every later
#: one back until it was repaired: gaps of 0.25-1.4 s in 120 Hz joint states from sim_driver
#: on this machine, while the driver ticked on time.
FEEDBACK = QoSProfile(reliability=ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST,
                      depth=10)
