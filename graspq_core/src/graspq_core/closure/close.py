"""Static closing of a hand on a fixed object in pybullet: the thesis's "candidate grasp".

The object is a static triangle mesh at the world origin (so world frame = object frame); the hand's
base is fixed, its joints reset to the preshape; by default it moves along the candidate's approach
ray until it first touches the object and backs off by the candidate's standoff (OpenRAVE's
grasper, which made the thesis's candidates; ``ClosureSettings.approach='pose'`` uses the pose as
given). The fingers are then closed by the hand's rule (:func:`graspq_core.closure.drive.close_hand`)
with position-controlled, torque-limited motors until every motor stalls or reaches its limit. The
contacts (:func:`graspq_core.closure.contacts.read_contacts`) give the grasp and its metrics.
Conventions: docs/hands.md.
"""

import numpy as np
from scipy.spatial.transform import Rotation

from graspq_core.closure.contacts import in_collision, read_contacts, signed_distance
from graspq_core.closure.drive import close_hand
from graspq_core.closure.projection import on_original_surface
from graspq_core.closure.scene import get_scene
from graspq_core.closure.settings import ClosureResult
from graspq_core.errors import InputError
from graspq_core.hands import load_hand
from graspq_core.metrics.adapters import evaluate_contacts
from graspq_core.types import Grasp, Pose

def _palm_inside(obj, hand, position, quat):
    # pybullet's concave meshes are hollow shells: a hand wholly inside touches nothing. The
    # bounded static mesh answers when it is closed (its cost does not grow with the mesh's).
    mesh = getattr(obj, 'mesh', None)
    geometry = getattr(obj, 'collision', None)
    if geometry is not None and not geometry.exact and geometry.static_mesh.is_watertight:
        mesh = geometry.static_mesh
    if mesh is None or not mesh.is_watertight:
        return False
    palm = position + hand.palm_offset * Rotation.from_quat(quat).as_matrix()[:, 2]
    return bool(mesh.contains(palm[None, :])[0])


def approach_to_contact(hb, object_body, position, rotation, standoff, settings):
    """Move the hand along its +z axis until it touches the object, then back off.

    The hand starts ``settings.retreat`` behind ``position`` and advances by conservative steps
    (the current clearance, which no translation can undercut), as OpenRAVE's grasper does with
    fixed steps; then it backs off by ``standoff``.

    Parameters
    ----------
    hb : HandBody, already reset to the preshape
    position : (3,) float, m, candidate base position (object frame = world)
    rotation : (3, 3) float, candidate base orientation
    standoff : float, m

    Returns
    -------
    (3,) float, the base position to close from, or None when the hand is never free of the
    object along the ray, or never reaches it.
    """
    quat = Rotation.from_matrix(rotation).as_quat()
    axis = rotation[:, 2]
    t = -settings.retreat
    hb.place(position + t * axis, quat)
    # pybullet returns every triangle within the horizon, so keep it short: far-away queries
    # then find nothing and cost little
    horizon = 0.02
    clearance = signed_distance(hb.client, hb.body, object_body, horizon)
    if clearance < 0:
        return None
    touch = 5e-4
    while clearance > touch:
        t += max(clearance - touch / 2, touch / 2)
        if t > settings.retreat:
            return None
        hb.place(position + t * axis, quat)
        clearance = signed_distance(hb.client, hb.body, object_body, horizon)
    if clearance < -settings.penetration_tol:
        t -= touch
    return position + (t - standoff) * axis


def close_candidate(obj, hand, candidate, client=None, settings=None, metrics=True):
    """Close a hand on a fixed object from a candidate pose and preshape.

    Parameters
    ----------
    obj : objects.ObjectModel (uses ``collision_path``, ``center``, ``distance_max``)
    hand : HandModel or hand name
    candidate : candidates.Candidate (uses ``pose``, the hand base in the object frame, and
        ``preshape``, joint name -> value; mimic joints follow their leaders)
    client : int or None, pybullet client (default: one DIRECT client per process)
    settings : ClosureSettings or None (only used when the client's scene is first made)
    metrics : bool, compute the metrics (needs graspq_core.metrics)

    Returns
    -------
    ClosureResult
    """
    hand = load_hand(hand)
    scene = get_scene(client, settings)
    settings = scene.settings
    hb = scene.hand(hand)
    body = scene.object(obj)
    scene.activate(hb, body)
    pose = candidate.pose
    if getattr(pose, 'frame_id', 'object') not in ('object', 'world'):
        raise InputError(f'candidate pose must be in the object frame, not {pose.frame_id!r}')
    position = np.asarray(pose.position, dtype=float)
    quat = np.asarray(pose.quaternion, dtype=float)
    config = dict(hand.preshapes[0])
    preshape = dict(candidate.preshape or {})
    for follower, (leader, mult) in hand.mimic.items():
        if leader in preshape and follower not in preshape:
            preshape[follower] = mult * float(preshape[leader])
    config.update(preshape)
    q0 = hb.reset(config)
    if settings.approach == 'contact':
        standoff = float((getattr(candidate, 'approach', None) or {}).get('standoff', 0.0))
        position = approach_to_contact(hb, body, position, Rotation.from_quat(quat).as_matrix(),
                                       standoff, settings)
        if position is None:
            return ClosureResult('in_collision', None, None, 0, {'approach': 'blocked'})
    elif settings.approach != 'pose':
        raise InputError(f"closure approach must be 'contact' or 'pose', not {settings.approach!r}")
    hb.place(position, quat)
    pose_obj = Pose(position.copy(), quat.copy(), 'object')
    if in_collision(hb.client, hb.body, body, settings.penetration_tol) \
            or _palm_inside(obj, hand, position, quat):
        return ClosureResult('in_collision', None, None, 0, {})
    steps, info = close_hand(hb, q0, settings)
    contacts = read_contacts(hb.client, hb.body, body, hb.link_names, hand.link_chains,
                             settings.contact_tol, settings.merge_radius)
    contacts = on_original_surface(obj, contacts, settings.contact_tol)
    q = hb.positions()
    # a solver blow-up shows as joints pushed past their limits or absurd contact forces
    info['unstable'] = bool(np.any(q < hb.lower - 0.05) or np.any(q > hb.upper + 0.05)
                            or any(c.force > 1e4 for c in contacts))
    joints, _ = hand.joint_data(hb.body, hb.client, hb.index)
    grasp = Grasp(contacts=contacts, joints=joints, hand_pose=pose_obj,
                  joint_names=tuple(hb.names), joint_positions=q)
    if not contacts:
        return ClosureResult('no_contact', grasp, None, steps, info)
    evaluated = None
    if metrics:
        evaluated = evaluate_contacts(obj, hand, contacts, joints)
        if evaluated.error is not None:
            # a degenerate contact set must not stop a batch; the grasp is kept, metrics left out
            info['metrics_error'] = evaluated.error
            evaluated = None
    return ClosureResult('ok', grasp, evaluated, steps, info)
