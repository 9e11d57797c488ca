"""object_tracker: publishes the tracked object pose on object_pose (relative to the node's
namespace, /graspq by default).

It adds tracking noise to the ground-truth pose of the simulated scene: the pose received on
``ground_truth_topic`` (published by the executor's simulation), or, with ``ground_truth_topic``
empty, the static pose given by parameters. With a ground-truth topic it publishes nothing until
the first ground truth arrives: a tracker that has not seen the object has no estimate to give,
and a made-up pose would let the ranker plan against it. In a real stack, remap an external
tracker to object_pose instead. Poses outside the fixed frame or the workspace are ignored (with a
warning).

QoS: reliable, volatile, keep last 5: compatible with reliable and best-effort subscribers.

tf: every estimate is also the transform ``frame_id`` (``world``) <- ``object_frame``
(``object``, the frame candidates are expressed in) on ``/tf``, with the estimate's stamp, so
RViz, Foxglove and the ranker's markers place the object where the tracker sees it.
"""

from geometry_msgs.msg import PoseStamped
import numpy as np

from graspq_core.errors import InputError
from graspq_core.tracking import noisy_pose, TrackingNoise
from graspq_core.types import Pose
from graspq_nodes import names, qos
from graspq_nodes import validation as check
from graspq_nodes.conversions import pose_to_msg
from graspq_nodes.guard import GuardedNode
from graspq_nodes.spin import declare, run


class ObjectTracker(GuardedNode):
    """Publish the noisy object pose at a fixed rate."""

    def __init__(self):
        super().__init__('object_tracker')
        ro = {'read_only': True}
        rate = declare(self, 'rate_hz', 10.0, 'publishing rate, Hz (> 0)', **ro)
        frame = declare(self, 'frame_id', 'world', 'frame of the published pose (the fixed '
                        'frame)', **ro)
        declare(self, 'object_id', 'bottle', 'object being tracked (informative)', **ro)
        position = declare(self, 'position', [0.5, 0.0, 0.3],
                           'static ground-truth position (x, y, z), m (used when '
                           'ground_truth_topic is empty)', **ro)
        orientation = declare(self, 'orientation', [0.0, 0.0, 0.0, 1.0],
                              'static ground-truth quaternion (x, y, z, w) (used when '
                              'ground_truth_topic is empty)', **ro)
        self._noise = TrackingNoise(
            declare(self, 'position_noise', 0.003, 'tracking noise, m per axis', **ro),
            declare(self, 'orientation_noise', 0.02, 'tracking noise, rad per axis', **ro)
        ).validate()
        self._rng = np.random.default_rng(check.seed(
            declare(self, 'seed', 0, 'seed of the noise generator', **ro)))
        self._object_frame = declare(self, 'object_frame', 'object',
                                     'tf frame of the tracked object: each estimate is also '
                                     "published on /tf as frame_id <- object_frame ('' = no "
                                     '/tf)', **ro)
        truth_topic = declare(self, 'ground_truth_topic', names.OBJECT_POSE_TRUE,
                              'ground-truth pose from the simulation ("" = static pose only)',
                              **ro)
        self.workspace = check.Workspace.declare(self)
        if not 0 < rate <= 1000:
            raise InputError(f'rate_hz must be in (0, 1000], got {rate}')
        if len(position) != 3 or len(orientation) != 4:
            raise InputError('position needs 3 values and orientation 4 (x, y, z, w)')
        q = np.array(orientation, float)
        if not (np.isfinite(q).all() and np.isclose(np.linalg.norm(q), 1.0, atol=1e-3)):
            raise InputError('orientation is not a unit quaternion')
        self.workspace = check.Workspace(frame, self.workspace.low, self.workspace.high)
        # the static pose is checked either way; with a ground-truth topic, nothing is known
        # until its first message
        static = self.workspace.object_pose(pose_to_msg(Pose(np.array(position, float), q, frame)),
                                            'position')
        # (pose, stamp of the ground truth it is, None for the static pose): one tuple, so the
        # timer never pairs a pose with another pose's stamp
        self._truth = None if truth_topic else (static, None)
        self._publisher = self.create_publisher(PoseStamped, names.OBJECT_POSE, qos.POSE)
        self._tf = None
        if self._object_frame:
            from tf2_msgs.msg import TFMessage

            from graspq_nodes.tf_publishing import TF_QOS
            self._tf = self.create_publisher(TFMessage, '/tf', TF_QOS)
        if truth_topic:
            self.guarded_subscription(PoseStamped, truth_topic, self._on_truth, qos.POSE)
        self.guarded_timer(1.0 / rate, self._publish)

    def _on_truth(self, msg):
        try:
            truth = self.workspace.object_pose(msg, 'ground-truth pose')
        except InputError as exc:
            self.get_logger().warning(f'ignoring ground-truth pose: {exc}')
            return
        self._truth = (truth, msg.header.stamp)

    def _publish(self):
        seen = self._truth
        if seen is None:
            return
        truth, stamp = seen
        estimate = noisy_pose(truth, self._noise, self._rng)
        # an estimate is stamped with the time of what it measured, as a camera tracker stamps
        # with its frame's time: a consumer that moved the object at t waits for a stamp >= t
        # instead of trusting arrival order, which load reorders
        if stamp is None or (stamp.sec == 0 and stamp.nanosec == 0):
            stamp = self.get_clock().now().to_msg()
        self._publisher.publish(pose_to_msg(estimate, stamp))
        if self._tf is not None:
            from tf2_msgs.msg import TFMessage

            from graspq_nodes.tf_publishing import transform_msg
            self._tf.publish(TFMessage(transforms=[transform_msg(
                estimate.frame_id, self._object_frame, estimate.matrix(), stamp)]))


def main(args=None):
    return run(ObjectTracker, args)


if __name__ == '__main__':
    main()
