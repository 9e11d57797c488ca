"""RViz / Foxglove markers of ranked grasps, coloured by predicted success (red -> green), and of
the object's mesh. Markers are ``frame_locked``: RViz and Foxglove re-place them with the latest
transform of their frame, so markers in the tracked object's frame follow the object."""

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
            m.frame_locked = True
            out.markers.append(m)
    return out


#: Triangles an object marker carries at most (a scan of 80,000 faces is 5.8 MB a message).
MAX_TRIANGLES = 20_000


def object_marker(mesh, frame_id, stamp, pose=None, colour=(0.75, 0.75, 0.8, 1.0)):
    """Marker (TRIANGLE_LIST, ns 'object') of a trimesh mesh in its own frame, placed at
    ``pose`` (types.Pose in ``frame_id``; None: the mesh frame is ``frame_id``). Meshes over
    :data:`MAX_TRIANGLES` faces are drawn with every k-th face, enough to see the object."""
    marker = Marker(ns='object', id=0, type=Marker.TRIANGLE_LIST, action=Marker.ADD,
                    color=ColorRGBA(r=colour[0], g=colour[1], b=colour[2], a=colour[3]))
    marker.header.frame_id, marker.header.stamp = frame_id, stamp
    marker.frame_locked = True
    if pose is None:
        marker.pose.orientation.w = 1.0
    else:
        marker.pose = pose_to_msg(pose).pose
    marker.scale.x = marker.scale.y = marker.scale.z = 1.0
    faces = np.asarray(mesh.faces)
    faces = faces[::int(np.ceil(len(faces) / MAX_TRIANGLES))] if len(faces) > MAX_TRIANGLES \
        else faces
    corners = np.asarray(mesh.vertices, float)[faces.reshape(-1)]
    marker.points = [Point(x=float(x), y=float(y), z=float(z)) for x, y, z in corners]
    return marker
