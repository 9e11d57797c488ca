"""object_tracker: publishes the tracked object pose on /graspq/object_pose.

It adds tracking noise to the ground-truth pose of the simulated scene: the pose received on
``ground_truth_topic`` (published by the executor's simulation) or, until one arrives, the static
pose given by parameters. In a real stack, remap an external tracker to /graspq/object_pose instead.

QoS: reliable, volatile, keep last 5; compatible with reliable and best-effort subscribers.
"""

import numpy as np
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.qos import QoSProfile, ReliabilityPolicy, DurabilityPolicy, HistoryPolicy
from geometry_msgs.msg import PoseStamped

from graspq_core.errors import InputError
from graspq_core.tracking import TrackingNoise, noisy_pose
from graspq_core.types import Pose
from graspq_nodes.conversions import pose_from_msg, pose_to_msg

POSE_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE,
                      history=HistoryPolicy.KEEP_LAST, depth=5)


class ObjectTracker(Node):
    """Publish the noisy object pose at a fixed rate."""

    def __init__(self):
        super().__init__('object_tracker')
        d = self.declare_parameter
        d('rate_hz', 10.0, ParameterDescriptor(description='publishing rate, Hz (> 0)'))
        d('frame_id', 'world', ParameterDescriptor(description='frame of the published pose'))
        d('object_id', 'bottle', ParameterDescriptor(description='object being tracked'))
        d('position', [0.6, 0.0, 0.0], ParameterDescriptor(
            description='static ground-truth position (x, y, z), m, until ground truth arrives'))
        d('orientation', [0.0, 0.0, 0.0, 1.0], ParameterDescriptor(
            description='static ground-truth quaternion (x, y, z, w)'))
        d('position_noise', 0.003, ParameterDescriptor(description='tracking noise, m per axis'))
        d('orientation_noise', 0.02, ParameterDescriptor(description='tracking noise, rad per axis'))
        d('seed', 0, ParameterDescriptor(description='seed of the noise generator'))
        d('ground_truth_topic', '/graspq/sim/object_pose_true', ParameterDescriptor(
            description='ground-truth pose from the simulation ("" = static pose only)'))

        rate = self.get_parameter('rate_hz').value
        if not rate > 0:
            raise InputError(f'rate_hz must be > 0, got {rate}')
        self._noise = TrackingNoise(self.get_parameter('position_noise').value,
                                    self.get_parameter('orientation_noise').value).validate()
        self._rng = np.random.default_rng(self.get_parameter('seed').value)
        self._truth = Pose(np.array(self.get_parameter('position').value, float),
                           np.array(self.get_parameter('orientation').value, float),
                           self.get_parameter('frame_id').value)
        self._publisher = self.create_publisher(PoseStamped, '/graspq/object_pose', POSE_QOS)
        truth_topic = self.get_parameter('ground_truth_topic').value
        if truth_topic:
            self.create_subscription(PoseStamped, truth_topic, self._on_truth, POSE_QOS)
        self.create_timer(1.0 / rate, self._publish)

    def _on_truth(self, msg):
        try:
            self._truth = pose_from_msg(msg)
        except InputError as exc:
            self.get_logger().warning(f'ignoring ground-truth pose: {exc}')

    def _publish(self):
        estimate = noisy_pose(self._truth, self._noise, self._rng)
        self._publisher.publish(pose_to_msg(estimate, self.get_clock().now().to_msg()))


def main(args=None):
    rclpy.init(args=args)
    node = None
    try:
        node = ObjectTracker()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
