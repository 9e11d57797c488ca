"""What a closure tells beyond the ten metrics: where the hand touches, with what, and how.

The ranking model reads these with the metrics (``learning.datasets.SIGNALS['QFOGC']``); they are
known before execution, from the one closing model. One function computes them from arrays
(:func:`closure_features`), so that an in-process ranking (a ClosureResult), a try table (the
candidate table's contacts and joints) and the ROS nodes (a GraspEvaluation) give the same values.

=====================  =========================================================================
name                   meaning
=====================  =========================================================================
n_contacts             contacts of the closed hand on the object
n_fingers              fingers with at least one contact
palm_contacts          contacts on the palm (the hand's root link)
proximal_contacts      contacts on a finger link that is not its last (distal) one
distal_contacts        contacts on a finger's last link
contact_spread         m, the largest distance between two contacts
contact_height         where the contacts are along the object's height: mean of
                       (contact - centre) . up over the object's size (up = -gravity)
approach_gravity       cosine between the approach (hand +z) and gravity: 1 from above, 0 level
palm_distance          m, palm centre (hand base + palm offset along +z) to the object's centre,
                       over the object's size
closing_fraction       mean over the closing joints of how far they closed, 0 (lower limit) to
                       1 (upper limit)
=====================  =========================================================================
"""

import numpy as np

from graspq_core.constants import CLOSURE_FEATURES

__all__ = ['CLOSURE_FEATURES', 'closure_features', 'features_of_closure', 'features_of_record',
           'features_of_row', 'link_kinds']



def link_kinds(hand):
    """dict link name -> (finger name or '', 'palm' | 'proximal' | 'distal') of a hand."""
    kinds = {hand.root_link: ('', 'palm')}
    for finger, links in hand.fingers.items():
        for link in links:
            kinds[link] = (finger, 'distal' if link == links[-1] else 'proximal')
    return kinds


def closure_features(hand, points, links, hand_pose, joint_names, joint_positions, gravity,
                     center, size):
    """The closure features of one closed grasp.

    Parameters
    ----------
    hand : HandModel (``root_link``, ``fingers``, ``closing_joints``, ``limits``, ``palm_offset``)
    points : (n, 3) float, m, contact points in the object frame
    links : (n,) str, the hand link of each contact
    hand_pose : (4, 4) float, the hand base in the object frame (the pose it closed from)
    joint_names : sequence of str; joint_positions : (m,) float, the closed hand's joints
    gravity : (3,) float, unit, gravity in the object frame
    center : (3,) float, m, the object's centre; size : float, m, its radius (``distance_max``)

    Returns
    -------
    dict name -> float, the :data:`CLOSURE_FEATURES`
    """
    points = np.asarray(points, float).reshape(-1, 3)
    gravity = np.asarray(gravity, float)
    size = max(float(size), 1e-6)
    kinds = link_kinds(hand)
    touched = [kinds.get(str(link), ('', 'palm')) for link in links]
    out = {'n_contacts': float(len(points)),
           'n_fingers': float(len({f for f, _ in touched if f})),
           'palm_contacts': float(sum(k == 'palm' for _, k in touched)),
           'proximal_contacts': float(sum(k == 'proximal' for _, k in touched)),
           'distal_contacts': float(sum(k == 'distal' for _, k in touched))}
    if len(points) >= 2:
        out['contact_spread'] = float(np.max(np.linalg.norm(points[:, None] - points[None],
                                                            axis=2)))
    else:
        out['contact_spread'] = 0.0
    out['contact_height'] = float(np.mean((points - center) @ -gravity) / size) \
        if len(points) else float('nan')
    pose = np.asarray(hand_pose, float)
    out['approach_gravity'] = float(pose[:3, 2] @ gravity)
    palm = pose[:3, 3] + float(hand.palm_offset) * pose[:3, 2]
    out['palm_distance'] = float(np.linalg.norm(palm - np.asarray(center, float)) / size)
    q = dict(zip(joint_names, np.asarray(joint_positions, float)))
    fractions = []
    for name in hand.closing_joints:
        if name in q:
            low, high = hand.limits[name]
            if high > low:
                fractions.append((q[name] - low) / (high - low))
    out['closing_fraction'] = float(np.mean(fractions)) if fractions else float('nan')
    return out


def features_of_row(hand, row, gravity, center, size):
    """:func:`closure_features` of a candidate table row (``candidates.csv``: the pose it closed
    from, its ``contacts`` and ``joint_positions`` as JSON); NaN for every feature when the row
    has no contacts."""
    import json

    from scipy.spatial.transform import Rotation
    contacts = json.loads(row.get('contacts') or '[]')
    if not contacts:
        return dict.fromkeys(CLOSURE_FEATURES, float('nan'))
    joints = json.loads(row.get('joint_positions') or '{}')
    pose = np.eye(4)
    pose[:3, 3] = [float(row[f'pose_{k}']) for k in 'xyz']
    pose[:3, :3] = Rotation.from_quat([float(row[f'pose_q{k}']) for k in 'xyzw']).as_matrix()
    return closure_features(hand, [c['point'] for c in contacts], [c['link'] for c in contacts],
                            pose, list(joints), list(joints.values()), gravity, center, size)


def features_of_record(obj, hand, record):
    """:func:`closure_features` of an executed try (types.ExperimentalGrasp: contacts in the
    object frame, hand and true object poses in the world frame, its gravity)."""
    if not record.contacts:
        return dict.fromkeys(CLOSURE_FEATURES, float('nan'))
    hand_pose = np.linalg.inv(record.true_object_pose.matrix()) @ record.hand_pose.matrix()
    return closure_features(hand, [c.point for c in record.contacts],
                            [c.link for c in record.contacts], hand_pose, record.joint_names,
                            record.joint_positions if record.joint_positions is not None else [],
                            record.gravity, obj.center, obj.distance_max)


def features_of_closure(obj, hand, result, gravity):
    """:func:`closure_features` of a :class:`~graspq_core.closure.ClosureResult` (NaN for every
    feature when it has no grasp)."""
    grasp = result.grasp
    if grasp is None:
        return dict.fromkeys(CLOSURE_FEATURES, float('nan'))
    return closure_features(hand, [c.point for c in grasp.contacts],
                            [c.link for c in grasp.contacts], grasp.hand_pose.matrix(),
                            grasp.joint_names, grasp.joint_positions, gravity, obj.center,
                            obj.distance_max)
