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
