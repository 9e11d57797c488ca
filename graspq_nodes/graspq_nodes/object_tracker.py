"""object_tracker: publishes the tracked object pose on /graspq/object_pose.

It adds tracking noise to the ground-truth pose of the simulated scene: the pose received on
``ground_truth_topic`` (published by the executor's simulation), or, with ``ground_truth_topic``
empty, the static pose given by parameters. With a ground-truth topic it publishes nothing until
the first ground truth arrives: a tracker that has not seen the object has no estimate to give,
and a made-up pose would let the ranker plan against it. In a real stack, remap an external tracker to /graspq/object_pose instead.

QoS: reliable, volatile, keep last 5: compatible with reliable and best-effort subscribers.
"""

from geometry_msgs.msg import PoseStamped
import numpy as np
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from graspq_core.errors import InputError
from graspq_core.tracking import noisy_pose, TrackingNoise
from graspq_core.types import Pose
from graspq_nodes.conversions import pose_from_msg, pose_to_msg
from graspq_nodes.spin import declare, run

POSE_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE,
                      history=HistoryPolicy.KEEP_LAST, depth=5)


class ObjectTracker(Node):
    """Publish the noisy object pose at a fixed rate."""

    def __init__(self):
        super().__init__('object_tracker')
        rate = declare(self, 'rate_hz', 10.0, 'publishing rate, Hz (> 0)')
        frame = declare(self, 'frame_id', 'world', 'frame of the published pose (world or base_link)')
        declare(self, 'object_id', 'bottle', 'object being tracked (informative)')
        position = declare(self, 'position', [0.5, 0.0, 0.3],
                           'static ground-truth position (x, y, z), m (used when '
                           'ground_truth_topic is empty)')
        orientation = declare(self, 'orientation', [0.0, 0.0, 0.0, 1.0],
                              'static ground-truth quaternion (x, y, z, w) (used when '
                              'ground_truth_topic is empty)')
        self._noise = TrackingNoise(
            declare(self, 'position_noise', 0.003, 'tracking noise, m per axis'),
            declare(self, 'orientation_noise', 0.02, 'tracking noise, rad per axis')).validate()
        self._rng = np.random.default_rng(declare(self, 'seed', 0, 'seed of the noise generator'))
        truth_topic = declare(self, 'ground_truth_topic', '/graspq/sim/object_pose_true',
                              'ground-truth pose from the simulation ("" = static pose only)')
        if not rate > 0:
            raise InputError(f'rate_hz must be > 0, got {rate}')
        if len(position) != 3 or len(orientation) != 4:
            raise InputError('position needs 3 values and orientation 4 (x, y, z, w)')
        q = np.array(orientation, float)
        if not np.isclose(np.linalg.norm(q), 1.0, atol=1e-3):
            raise InputError('orientation is not a unit quaternion')
        # with a ground-truth topic, nothing is known until its first message
        self._truth = None if truth_topic else Pose(np.array(position, float), q, frame)
        self._publisher = self.create_publisher(PoseStamped, '/graspq/object_pose', POSE_QOS)
        if truth_topic:
            self.create_subscription(PoseStamped, truth_topic, self._on_truth, POSE_QOS)
        self.create_timer(1.0 / rate, self._publish)

    def _on_truth(self, msg):
        try:
            self._truth = pose_from_msg(msg)
        except InputError as exc:
            self.get_logger().warning(f'ignoring ground-truth pose: {exc}')

    def _publish(self):
        if self._truth is None:
            return
        estimate = noisy_pose(self._truth, self._noise, self._rng)
        self._publisher.publish(pose_to_msg(estimate, self.get_clock().now().to_msg()))


def main(args=None):
    return run(ObjectTracker, args)


if __name__ == '__main__':
    main()
