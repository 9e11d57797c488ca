"""Markers and transforms that let Foxglove's 3D panel (and RViz) show a try.

Frames: the poses' own frame (usually ``world``) is the root; ``object`` is the true object pose
and ``hand`` the hand base (+z = approach). Contacts are drawn in ``object``, the hand in its
pose's frame. Every marker and transform of a try carries the try's simulation stamp, because the
3D panel looks transforms up by ``header.stamp``.
"""

import numpy as np

from graspq_core.bags.convert import pose_dict, time_dict

OBJECT_FRAME = 'object'
HAND_FRAME = 'hand'

# RGBA per score: held / dropped / not valid
SCORE_COLORS = {'SUCCESS': (0.10, 0.75, 0.25, 0.8), 'FAIL': (0.85, 0.15, 0.10, 0.8),
                'UNKNOWN': (0.55, 0.55, 0.55, 0.6)}

# visualization_msgs/Marker constants
ARROW, CUBE, SPHERE, TEXT_VIEW_FACING = 0, 1, 2, 9
ADD, DELETEALL = 0, 3


def transform_dict(parent, child, pose, seconds):
    """``geometry_msgs/TransformStamped`` dict: ``parent`` <- ``child`` given by ``pose``."""
    p = pose_dict(pose)
    return {'header': {'stamp': time_dict(seconds), 'frame_id': parent},
            'child_frame_id': child,
            'transform': {'translation': p['position'], 'rotation': p['orientation']}}


def try_transforms(object_pose, hand_pose, seconds):
    """``tf2_msgs/TFMessage`` dict with world->object and world->hand at one time (s)."""
    transforms = []
    if object_pose is not None:
        transforms.append(transform_dict(object_pose.frame_id, OBJECT_FRAME, object_pose, seconds))
    if hand_pose is not None:
        transforms.append(transform_dict(hand_pose.frame_id, HAND_FRAME, hand_pose, seconds))
    return {'transforms': transforms}


def try_markers(record, scale=0.01):
    """``visualization_msgs/MarkerArray`` dict of a finished try, coloured by its score.

    The array starts with a DELETEALL so that the previous try's markers disappear, then the hand
    (palm box and approach arrow), the contacts (spheres and normal arrows) and a label.

    Parameters
    ----------
    record : types.ExperimentalGrasp
    scale : float, metres, contact sphere diameter (arrows and the palm scale with it)
    """
    stamp = time_dict(record.stamp)
    color = dict(zip('rgba', SCORE_COLORS.get(record.score, SCORE_COLORS['UNKNOWN'])))
    hand_frame = record.hand_pose.frame_id

    def marker(ns, mid, mtype, frame, pose=None, size=(scale,) * 3, points=(), text=''):
        return {'header': {'stamp': stamp, 'frame_id': frame}, 'ns': ns, 'id': mid,
                'type': mtype, 'action': ADD,
                'pose': pose or {'orientation': {'w': 1.0}},
                'scale': dict(zip('xyz', map(float, size))), 'color': color,
                'points': [dict(zip('xyz', map(float, p))) for p in points], 'text': text}

    hand = pose_dict(record.hand_pose)
    # arrow along the hand's +z (approach), from the mounting face 8 cm out
    approach = record.hand_pose.matrix()[:3, 2]
    origin = np.asarray(record.hand_pose.position, dtype=float)
    markers = [
        {'header': {'stamp': stamp, 'frame_id': hand_frame}, 'action': DELETEALL},
        marker('hand', 0, CUBE, hand_frame, hand, size=(8 * scale, 3 * scale, scale)),
        marker('approach', 0, ARROW, hand_frame, size=(0.3 * scale, 0.6 * scale, 0.0),
               points=(origin, origin + 8 * scale * approach)),
        marker('label', 0, TEXT_VIEW_FACING, hand_frame,
               {'position': dict(zip('xyz', map(float, origin - 3 * scale * approach))),
                'orientation': {'w': 1.0}},
               size=(0, 0, 2 * scale), text=f'{record.try_id} {record.score}'),
    ]
    for i, c in enumerate(record.contacts):
        p = np.asarray(c.point, dtype=float)
        n = np.asarray(c.normal, dtype=float)
        markers.append(marker('contacts', i, SPHERE, OBJECT_FRAME,
                              {'position': dict(zip('xyz', map(float, p))),
                               'orientation': {'w': 1.0}}))
        # normal points into the object: draw it arriving at the contact from outside
        markers.append(marker('normals', i, ARROW, OBJECT_FRAME,
                              size=(0.2 * scale, 0.4 * scale, 0.0),
                              points=(p - 3 * scale * n, p)))
    return {'markers': markers}
