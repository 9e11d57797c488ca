"""The one closing model: a hand closing on an object resting on its support, in pybullet.

Both the static closure (the candidate grasp the ranker predicts on) and step 5 of the lift
protocol (the executed grasp) close the same way: the object is a free body of its mass resting on
the table in one of its stable poses (:meth:`graspq_core.simulation.world.World.restore_rest`),
the hand is held by its mount constraint, its fingers are closed by the hand's rule
(:func:`~graspq_core.closure.drive.close_hand`) at the datasheet speed until every motor stalls,
they keep squeezing (:func:`~graspq_core.closure.drive.keep_squeezing`), and the contacts are
read by one reader (:func:`read_grasp`). The static closure is that close without the arm and
without perception or positioning noise: the hand is placed at the candidate pose directly
(:func:`close_candidate`), in a world without an arm (:func:`closure_world`). Settings: the
``closure`` section of ``simulation/config.yaml`` (:meth:`ClosureSettings.from_config`).
Conventions and the choices behind them: docs/hands.md, "Closure".
"""

import os
from typing import TYPE_CHECKING, Any

import numpy as np

from graspq_core.caching import SharedPool
from graspq_core.closure.contacts import in_collision, read_contacts, signed_distance
from graspq_core.closure.drive import close_hand, keep_squeezing
from graspq_core.closure.projection import on_original_surface
from graspq_core.closure.regions import add_regions, link_frames, link_surfaces, part_planes
from graspq_core.closure.settings import ClosureResult, ClosureSettings
from graspq_core.errors import InputError
from graspq_core.hands import load_hand
from graspq_core.metrics.adapters import evaluate_contacts
from graspq_core.types import Grasp, Joint, Pose

if TYPE_CHECKING:
    from contextlib import AbstractContextManager

    from graspq_core.candidates import Candidate
    from graspq_core.hands.model import HandModel
    from graspq_core.objects.model import ObjectModel
    from graspq_core.simulation.world import World

#: Idle armless worlds kept for the next closing, in all threads together (least recently used
#: closed first). Each is a pybullet client of 20-30 MiB (about 19 MiB of it the client's own
#: buffers). Worlds in use are not counted: one more per thread closing at that moment.
MAX_IDLE_WORLDS = 8


def _close_world(world):
    world.close()


def _connected(world):
    import pybullet as pb
    return pb.isConnected(world.client)


def _new_pool():
    return SharedPool(MAX_IDLE_WORLDS, on_evict=_close_world, alive=_connected)


#: The process's armless worlds (:func:`closure_world`).
WORLDS = _new_pool()


def _forget_parent_worlds():
    # a forked child inherits the parent's table (and maybe a held lock), not its clients
    global WORLDS
    WORLDS = _new_pool()


os.register_at_fork(after_in_child=_forget_parent_worlds)


def closure_world(obj: 'ObjectModel', hand: 'HandModel',
                  config: Any = None) -> 'AbstractContextManager[World]':
    """A context manager giving a world without an arm for closing ``hand`` on ``obj``, for the
    calling thread alone until the block ends (threads never share a pybullet client at once).

    Worlds are kept in :data:`WORLDS` between uses and lent to whichever thread asks next: a
    key (object, hand, config) has as many worlds as were in use at once, not one per thread
    that ever met it. Every closing restores the world's saved resting state first, so which
    world serves it does not change its result.

    Parameters
    ----------
    obj : ObjectModel; hand : HandModel or name
    config : simulation config Section, dict of overrides or None (the defaults)
    """
    from graspq_core.closure.cache import object_digest
    from graspq_core.simulation.world import World
    hand = load_hand(hand)
    # the mesh by its digest (computed once per object), not by collision_path: that writes
    # the whole mesh to an OBJ file, seconds for a scan the world never loads
    key = (getattr(obj, 'id', ''), getattr(obj, 'variant', ''), object_digest(obj),
           str(hand.urdf_path), repr(config))
    return WORLDS.borrow(key, lambda: World.create(obj, hand, config, arm=False))


def close_world_hand(world, q_open, settings):
    """Close the world's mounted hand from ``q_open`` until every motor stalls, then keep
    squeezing; the world's clock advances by the steps taken. Returns ``close_hand``'s info."""
    steps, info = close_hand(world.mhand, q_open, settings)
    world.steps += steps
    keep_squeezing(world.mhand, info)
    info['steps'] = steps
    return info


def read_grasp(world, world_from_object, settings):
    """The grasp the world's hand holds now, in the frame of ``world_from_object``.

    Returns
    -------
    contacts : list of types.Contact (on the object's original mesh, normals into it)
    joints : list of types.Joint (object frame)
    positions : (n,) float, the hand's joint vector
    """
    contacts = read_contacts(world.client, world.hand_body, world.object_body,
                             world.mhand.link_names, world.hand.link_chains, settings.contact_tol,
                             settings.merge_radius, world_from_object)
    inverse = np.linalg.inv(world_from_object)
    if settings.contact_regions and contacts:
        frames = link_frames(world.client, world.hand_body, world.mhand.link_names)
        contacts = add_regions(contacts, {link: inverse @ m for link, m in frames.items()},
                               link_surfaces(world.hand.urdf_path),
                               part_planes(world.object_shape_path), settings.region_tol,
                               settings.merge_radius)
    contacts = on_original_surface(world.obj, contacts, settings.contact_tol, parts=True)
    joints, _ = world.hand.joint_data(world.hand_body, world.client, world.mhand.index)
    return contacts, object_frame_joints(joints, inverse), world.mhand.positions()


def object_frame_joints(joints, inverse):
    """The joints (types.Joint, world frame) in the frame ``inverse`` (4, 4) maps into."""
    return [Joint(name=j.name, type=j.type, origin=inverse[:3, :3] @ j.origin + inverse[:3, 3],
                  axis=inverse[:3, :3] @ j.axis, position=j.position, lower=j.lower,
                  upper=j.upper) for j in joints]


def _palm_inside(obj, hand, grasp_in_object):
    # the approach measures distances to the object's surface: a hand wholly inside a closed
    # mesh would touch nothing. The bounded static mesh answers (its cost does not grow with the
    # mesh's)
    mesh = getattr(obj, 'mesh', None)
    geometry = getattr(obj, 'collision', None)
    if geometry is not None and not geometry.exact and geometry.static_mesh.is_watertight:
        mesh = geometry.static_mesh
    if mesh is None or not mesh.is_watertight:
        return False
    palm = grasp_in_object[:3, 3] + hand.palm_offset * grasp_in_object[:3, 2]
    return bool(mesh.contains(palm[None, :])[0])


def approach_to_contact(world, grasp, standoff, settings, support_margin=0.0):
    """Move the hand along its +z axis until it touches the object, then back off.

    The hand starts ``settings.retreat`` behind ``grasp`` and advances by conservative steps (the
    current clearance, which no translation can undercut), as OpenRAVE's grasper does with fixed
    steps; then it backs off by ``standoff``. With ``support_margin`` 0 only the object stops it
    and the table is checked at the end pose (:func:`close_candidate`); with a positive margin it
    also stops ``support_margin`` from the table, as a hand coming down stops short of the table
    (GraspIt's approachToContact stops at any contact).

    Parameters
    ----------
    world : World; grasp : (4, 4) float, world <- hand base at the candidate pose
    standoff : float, m
    support_margin : float, m

    Returns
    -------
    (4, 4) float, the pose to close from, or None when the hand is never free of the object along
    the ray, or never reaches it
    """
    axis = grasp[:3, 2]
    at = np.array(grasp, dtype=float)

    def place(t):
        at[:3, 3] = grasp[:3, 3] + t * axis
        world.place_hand(at)

    # pybullet returns every triangle within the horizon, so keep it short: far-away queries
    # then find nothing and cost little
    horizon = 0.02

    def gaps():
        """(to the object, to the table less the margin), m"""
        to_object = signed_distance(world.client, world.hand_body, world.object_body, horizon)
        if support_margin <= 0:
            return to_object, horizon
        to_table = signed_distance(world.client, world.hand_body, world.table,
                                   horizon + support_margin) - support_margin
        return to_object, to_table

    t = -settings.retreat
    place(t)
    to_object, to_table = gaps()
    if to_object < 0 or to_table < 0:
        return None
    touch = 5e-4
    while min(to_object, to_table) > touch:
        t += max(min(to_object, to_table) - touch / 2, touch / 2)
        if t > settings.retreat:
            return None
        place(t)
        to_object, to_table = gaps()
    if to_object < -settings.penetration_tol or to_table < -settings.penetration_tol:
        t -= touch
    place(t - standoff)
    return at.copy()


def close_candidate(obj: 'ObjectModel', hand: 'HandModel | str', candidate: 'Candidate',
                    orientation_id: int = 0, world: 'World | None' = None, config: Any = None,
                    metrics: bool = True) -> ClosureResult:
    """Close a hand on an object resting in stable pose ``orientation_id``, from a candidate.

    Parameters
    ----------
    obj : objects.ObjectModel (its mass matters: the object is free)
    hand : HandModel or hand name
    candidate : candidates.Candidate (``pose``: the hand base in the object frame; ``preshape``,
        joint name -> value, mimic joints follow their leaders; ``approach['standoff']``)
    orientation_id : int, the stable pose the object rests in (most probable first)
    world : World or None, an armless world of this object and hand (default: one lent by
        :func:`closure_world` of ``config`` for this closing)
    config : simulation config or overrides, used when ``world`` is None
    metrics : bool, compute the metrics

    Returns
    -------
    ClosureResult: ``grasp.hand_pose`` is the pose closed from (after the approach) in the
    object frame of the resting object; contacts and joints are in the object frame as closed
    (the object may have moved); ``info`` has the closing's stages, 'steps', 'moved' (m the
    object moved while closing), 'orientation_id' and, when in collision, 'with'
    """
    hand = load_hand(hand)   # resolved once here; everything below takes the HandModel
    if world is None:
        with closure_world(obj, hand, config) as lent:
            return _close(obj, hand, candidate, orientation_id, lent, metrics)
    return _close(obj, hand, candidate, orientation_id, world, metrics)


def _close(obj, hand, candidate, orientation_id, world, metrics):
    settings = ClosureSettings.from_config(world.cfg)
    pose = candidate.pose
    if getattr(pose, 'frame_id', 'object') not in ('object', 'world'):
        raise InputError(f'candidate pose must be in the object frame, not {pose.frame_id!r}')
    rest = world.resting_pose(orientation_id)
    world.restore_rest(orientation_id)   # the same start whatever closed before
    mh = world.mhand
    q0 = mh.reset(mh.configuration(candidate.preshape))
    grasp = rest @ pose.matrix()
    if settings.approach == 'contact':
        approach = getattr(candidate, 'approach', None) or {}
        grasp = approach_to_contact(world, grasp, float(approach.get('standoff', 0.0)), settings,
                                    float(approach.get('support_margin', 0.0) or 0.0))
        if grasp is None:
            world.park_robot()
            return ClosureResult('in_collision', None, None, 0,
                                 {'approach': 'blocked', 'with': 'object',
                                  'orientation_id': int(orientation_id)})
    elif settings.approach != 'pose':
        raise InputError(f"closure approach must be 'contact' or 'pose', not {settings.approach!r}")
    world.place_hand(grasp)
    in_object = np.linalg.inv(rest) @ grasp
    info: dict[str, Any] = {'orientation_id': int(orientation_id)}
    if in_collision(world.client, world.hand_body, world.object_body, settings.penetration_tol) \
            or _palm_inside(obj, hand, in_object):
        info['with'] = 'object'
    elif in_collision(world.client, world.hand_body, world.table, settings.penetration_tol):
        info['with'] = 'table'
    if 'with' in info:
        world.park_robot()
        return ClosureResult('in_collision', None, None, 0, info)
    info.update(close_world_hand(world, q0, settings))
    at_close = world.object_pose()
    info['moved'] = float(np.linalg.norm(at_close[:3, 3] - rest[:3, 3]))
    contacts, joints, q = read_grasp(world, at_close, settings)
    # a solver blow-up shows as joints pushed past their limits or absurd contact forces
    info['unstable'] = bool(np.any(q < mh.lower - 0.05) or np.any(q > mh.upper + 0.05)
                            or any(c.force > 1e4 for c in contacts))
    grasp_pose = Pose.from_matrix(in_object, 'object')
    result = Grasp(contacts=contacts, joints=joints, hand_pose=grasp_pose,
                   joint_names=tuple(mh.names), joint_positions=q)
    info['client'] = world.client
    status = 'ok' if contacts else 'no_contact'
    evaluated = None
    if metrics and contacts:
        evaluated = evaluate_contacts(obj, hand, contacts, joints)
        if evaluated.error is not None:
            # a degenerate contact set must not stop a batch; the grasp is kept, metrics left out
            info['metrics_error'] = evaluated.error
            evaluated = None
    return ClosureResult(status, result, evaluated, info['steps'], info)
