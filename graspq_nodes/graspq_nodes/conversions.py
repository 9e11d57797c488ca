"""The one module that knows both ROS messages and graspq_core types."""

import math

from geometry_msgs.msg import PoseStamped
import numpy as np

from graspq_core.errors import InputError
from graspq_core.types import Pose


def pose_to_msg(pose, stamp=None):
    """types.Pose -> geometry_msgs/PoseStamped (frame_id from the pose)."""
    msg = PoseStamped()
    msg.header.frame_id = pose.frame_id
    if stamp is not None:
        msg.header.stamp = stamp
    p, q = np.asarray(pose.position, float), np.asarray(pose.quaternion, float)
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = (float(v) for v in p)
    (msg.pose.orientation.x, msg.pose.orientation.y,
     msg.pose.orientation.z, msg.pose.orientation.w) = (float(v) for v in q)
    return msg


def pose_from_msg(msg, default_frame=None):
    """geometry_msgs/PoseStamped -> types.Pose; rejects NaN and non-unit quaternions."""
    frame = msg.header.frame_id or default_frame
    if not frame:
        raise InputError('pose has an empty header.frame_id')
    p = np.array([msg.pose.position.x, msg.pose.position.y, msg.pose.position.z])
    o = msg.pose.orientation
    q = np.array([o.x, o.y, o.z, o.w])
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(q))):
        raise InputError('pose contains NaN or infinite values')
    norm = float(np.linalg.norm(q))
    if not math.isclose(norm, 1.0, abs_tol=1e-3):
        raise InputError(f'pose quaternion is not normalised (|q| = {norm:.6g})')
    return Pose(p, q / norm, frame)
