"""RViz / Foxglove markers of ranked grasps, coloured by predicted success (red -> green)."""

from geometry_msgs.msg import Point
import numpy as np
from scipy.spatial.transform import Rotation
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from graspq_nodes.conversions import pose_to_msg


def success_colour(p, alpha=0.8):
    """Red (0) -> yellow (0.5) -> green (1)."""
    p = float(np.clip(p if np.isfinite(p) else 0.0, 0.0, 1.0))
    return ColorRGBA(r=float(min(1.0, 2 * (1 - p))), g=float(min(1.0, 2 * p)), b=0.1, a=alpha)


def grasp_markers(hand_poses, success, frame_id, stamp, approach_length=0.08):
    """MarkerArray: DELETEALL, then per grasp an approach arrow, a palm box and its rank.

    hand_poses : list of types.Pose (hand base, +z approach) in ``frame_id``
    success : (n,) float, predicted success probabilities
    """
    out = MarkerArray()
    clear = Marker(action=Marker.DELETEALL)
    clear.header.frame_id, clear.header.stamp = frame_id, stamp
    out.markers.append(clear)
    for i, (pose, p) in enumerate(zip(hand_poses, success)):
        rot = Rotation.from_quat(pose.quaternion)
        tip = np.asarray(pose.position, float) + rot.apply([0.0, 0.0, approach_length])
        colour = success_colour(p)
        arrow = Marker(ns='approach', id=i, type=Marker.ARROW, action=Marker.ADD, color=colour)
        arrow.points = [Point(x=float(a), y=float(b), z=float(c)) for a, b, c in
                        (pose.position, tip)]
        arrow.scale.x, arrow.scale.y, arrow.scale.z = 0.005, 0.01, 0.015
        palm = Marker(ns='palm', id=i, type=Marker.CUBE, action=Marker.ADD, color=colour)
        palm.pose = pose_to_msg(pose).pose
        palm.scale.x, palm.scale.y, palm.scale.z = 0.08, 0.03, 0.01
        text = Marker(ns='rank', id=i, type=Marker.TEXT_VIEW_FACING, action=Marker.ADD,
                      text=f'{i + 1}: {p:.2f}', color=ColorRGBA(r=1.0, g=1.0, b=1.0, a=1.0))
        text.pose.position.x, text.pose.position.y, text.pose.position.z = (float(v) for v in tip)
        text.pose.orientation.w = 1.0
        text.scale.z = 0.015
        for m in (arrow, palm, text):
            m.header.frame_id, m.header.stamp = frame_id, stamp
            out.markers.append(m)
    return out
