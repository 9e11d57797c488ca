"""The ten-step lift protocol of thesis 5.5.2 run in the simulated world: one try of a candidate.

Steps (``types.PROTOCOL_STEPS``): INITIAL_POSE, ESTIMATE_POSE, CHECK_FEASIBLE, APPROACH, CLOSE,
LIFT, HOLD, PLACE, OPEN, RETURN. Every try ends with a score (SUCCESS, FAIL, or UNKNOWN = Not
valid), the step its outcome was decided at (``last_step``; RETURN for a try that ran through)
and a reason code from :data:`REASONS`.

Kinematic (teleported) moves: the arm to its initial pose, to the pre-grasp pose and back to the
initial pose, where nothing is touched. Everything from the pre-grasp pose to the release is
simulated with the object free.
"""

from dataclasses import dataclass

import numpy as np

from graspq_core import constants
from graspq_core.closure import ClosureSettings, close_hand
from graspq_core.execution.arm import follow, noisy_matrix, pose_error, settle
from graspq_core.execution.world import gravity_in_object, matrix_pose
from graspq_core.metrics.adapters import evaluate_contacts
from graspq_core.tracking import TrackingNoise, noisy_pose
from graspq_core.types import ExperimentalGrasp, Joint, Pose

#: Reason codes of a try: code -> (score, meaning).
REASONS = {
    'ok': ('SUCCESS', 'the object was still held after the 3 s hold'),
    'ik_failed': ('UNKNOWN', 'no arm configuration reaches the pre-grasp or grasp pose within '
                             'the IK tolerance (step 3)'),
    'table_collision': ('UNKNOWN', 'the arm or hand would intersect the table at the pre-grasp '
                                   'or grasp pose (step 3)'),
    'collision_on_approach': ('UNKNOWN', 'the hand touched the object at the pre-grasp pose, or '
                                         'pushed it away while moving to the grasp pose (step 4)'),
    'approach_failed': ('UNKNOWN', 'the arm ended farther than reach_tolerance from the grasp '
                                   'pose (step 4)'),
    'object_moved_before_close': ('UNKNOWN', 'the object moved on its own before the hand '
                                             'closed (unstable resting pose, step 4)'),
    'no_contact_on_close': ('FAIL', 'the closed hand does not touch the object (step 5)'),
    'slipped_on_lift': ('FAIL', 'the object was not lifted with the hand (step 6)'),
    'dropped_on_hold': ('FAIL', 'the object fell out of the hand during the hold (step 7)'),
    'cancelled': ('UNKNOWN', 'the try was cancelled before its score was known'),
    'no_pose_estimate': ('UNKNOWN', 'no object pose estimate arrived from the tracker (step 2)'),
}


@dataclass
class TryResult:
    """One try: the experimental grasp plus bookkeeping.

    record : types.ExperimentalGrasp
    sim_time : float, simulated seconds of the try
    steps : list of str, the protocol steps run, in order
    cancelled : bool, a cancel request stopped the try early (after releasing the object)
    stream : dict or None, the time series of the try (the fields of
        :class:`graspq_core.bags.TryStream`: tracked_poses, true_object_poses, hand_poses,
        joint_states), sampled at ``protocol.record_rate``
    """

    record: ExperimentalGrasp
    sim_time: float
    steps: list
    cancelled: bool = False
    stream: dict = None


def _translate(z):
    matrix = np.eye(4)
    matrix[2, 3] = z
    return matrix


def _pose(matrix, frame='world'):
    return Pose.from_matrix(matrix, frame)


class _Try:
    """State of one running try (kept small: the steps are the methods of :func:`run_try`)."""

    def __init__(self, world, kin, on_step, cancel, try_index):
        self.world, self.kin = world, kin
        self.on_step, self.cancel, self.try_index = on_step, cancel, try_index
        self.steps = []
        self.start_steps = world.steps

    def enter(self, name):
        self.steps.append(name)
        if self.on_step is not None:
            self.on_step(name, self.try_index)

    def cancelled(self):
        return self.cancel is not None and bool(self.cancel())


def _object_frame_joints(joints, inverse):
    return [Joint(name=j.name, type=j.type, origin=inverse[:3, :3] @ j.origin + inverse[:3, 3],
                  axis=inverse[:3, :3] @ j.axis, position=j.position, lower=j.lower,
                  upper=j.upper) for j in joints]


def lift_height(obj, cfg):
    """m: 25 cm for large objects, 15 cm otherwise (thesis step 6; values from the config)."""
    p = cfg.protocol
    return float(p.lift_height_large if obj.size_class == 'large' else p.lift_height)


def feasible(world, kin, grasp, preshape=None, pregrasp_distance=None, clearance=0.0,
             closed=None):
    """Step 3's check for a grasp pose: reachable by IK and clear of the table.

    Leaves the arm in its initial pose.

    Parameters
    ----------
    world : World; kin : ArmKinematics
    grasp : (4, 4) float, world <- hand base at the grasp pose
    preshape : dict or None, the hand's joints during the check (None: as they are)
    pregrasp_distance : float or None (default ``protocol.pregrasp_distance``), m
    clearance : float, m, the robot must stay this far from the table (0: not penetrating)
    closed : dict or None, joint name -> value the static closure closed to (the candidate's
        ``closed_joints``): the fingers' sweep from ``preshape`` to it at the grasp pose must not
        go deeper than ``protocol.sweep_penetration`` into the table. The static closure has no
        table; fingers that wrap under a resting object would strike it, on a real robot too

    Returns
    -------
    reason : 'ok' | 'ik_failed' | 'table_collision'
    q_pre, q_grasp : (7,) float or None, arm joints at the pre-grasp and grasp poses
    """
    p = world.cfg.protocol
    d = float(p.pregrasp_distance if pregrasp_distance is None else pregrasp_distance)
    q_init = np.asarray(world.cfg.arm.initial_joints, float)
    q_pre, ok_pre, _ = kin.solve(grasp @ _translate(-d))
    if not ok_pre:
        return 'ik_failed', None, None
    q_grasp, ok_grasp, _ = kin.solve(grasp, q_pre)
    if not ok_grasp:
        return 'ik_failed', None, None
    reason = 'ok'
    if preshape is not None:
        world.mhand.reset(world.mhand.configuration(preshape))
    for q in (q_grasp, q_pre):
        world.set_arm(q, teleport_hand=True)
        if world.robot_touches(world.table, float(clearance)):
            reason = 'table_collision'
            break
    if reason == 'ok' and preshape is not None and closed:
        reason = _sweep_check(world, q_grasp, preshape, closed)
    world.set_arm(q_init, teleport_hand=True)
    return reason, q_pre, q_grasp


def _sweep_check(world, q_grasp, preshape, closed, samples=4):
    """'table_collision' when the fingers, swept linearly from the preshape to the static
    closure's closed joints with the arm at ``q_grasp``, go into the table; else 'ok'."""
    mh = world.mhand
    q_open = mh.configuration(preshape)
    q_closed = mh.configuration({**dict(preshape), **dict(closed)})
    depth = -float(world.cfg.protocol.get('sweep_penetration', 0.002))
    world.set_arm(q_grasp, teleport_hand=True)
    reason = 'ok'
    for s in np.linspace(0.0, 1.0, samples + 1)[1:]:
        mh.reset(q_open + s * (q_closed - q_open))
        if world.robot_touches(world.table, depth, hand_only=True):
            reason = 'table_collision'
            break
    mh.reset(q_open)
    return reason


def _fast_pose(matrix):
    position, quaternion = matrix_pose(matrix)
    return Pose(np.array(position), np.array(quaternion), 'world')


def _tracked(pose, noise, rng):
    # tracking.noisy_pose's model, without scipy's per-call overhead (10 samples per second)
    position = pose.position + rng.normal(0.0, noise.position_std, 3)
    rotvec = rng.normal(0.0, noise.orientation_std, 3)
    angle = float(np.linalg.norm(rotvec))
    axis = rotvec / angle if angle > 0 else np.zeros(3)
    dx, dy, dz = np.sin(angle / 2) * axis
    dw = np.cos(angle / 2)
    x, y, z, w = pose.quaternion
    quaternion = np.array([dw * x + dx * w + dy * z - dz * y, dw * y - dx * z + dy * w + dz * x,
                           dw * z + dx * y - dy * x + dz * w, dw * w - dx * x - dy * y - dz * z])
    return Pose(position, quaternion, pose.frame_id)


def _recorder(world, stream, noise, rng):
    names = tuple(world.mhand.names)

    def sample():
        t = world.sim_time
        true = _fast_pose(world.object_pose())
        stream['true_object_poses'].append((t, true))
        stream['tracked_poses'].append((t, _tracked(true, noise, rng)))
        stream['hand_poses'].append((t, _fast_pose(world.hand_pose())))
        stream['joint_states'].append((t, names, world.mhand.positions()))
    return sample


def run_try(world, kin, candidate, orientation_id=0, rng=None, try_index=0, ids=None,
            on_step=None, cancel=None, record_stream=True, estimate_pose=None):
    """Run the ten-step protocol once.

    Parameters
    ----------
    world : execution.world.World
    kin : execution.arm.ArmKinematics of the same robot
    candidate : candidates.Candidate (hand base pose in the object frame, preshape)
    orientation_id : int, which stable pose the object rests in
    rng : numpy.random.Generator or None, draws the tracking and arm noise
    try_index : int
    ids : dict or None with 'try_id', 'cluster_id', 'group_id' (defaults derived from the candidate)
    on_step : callable(step_name, try_index) or None, called as each step starts
    cancel : callable() -> bool or None, polled between steps; when it returns True the try
        stops, releasing the object first if the hand may hold it
    record_stream : bool, sample the try's time series (:attr:`TryResult.stream`)
    estimate_pose : callable(true Pose) -> Pose or None, or None; step 2's pose estimate (world
        frame), e.g. from a live tracker; None (the default) simulates the tracker's noise here.
        A callable returning None makes the try Not valid (``no_pose_estimate``)

    Returns
    -------
    TryResult
    """
    rng = np.random.default_rng() if rng is None else rng
    stream_rng = np.random.default_rng(rng.integers(2 ** 63))
    try:
        return _run(world, kin, candidate, orientation_id, rng, stream_rng, try_index, ids,
                    on_step, cancel, record_stream, estimate_pose)
    finally:
        world.recorder = None


def _run(world, kin, candidate, orientation_id, rng, stream_rng, try_index, ids, on_step,
         cancel, record_stream, estimate_pose=None):
    cfg, obj, hand = world.cfg, world.obj, world.hand
    p, arm = cfg.protocol, cfg.arm
    t = _Try(world, kin, on_step, cancel, try_index)
    mh = world.mhand
    q_open = mh.configuration(candidate.preshape)
    ids = dict(ids or {})
    cluster_id = ids.get('cluster_id', constants.cluster_id(candidate.id, orientation_id,
                                                           obj.variant))
    rest = world.resting_pose(orientation_id)
    record = ExperimentalGrasp(
        try_id=ids.get('try_id', constants.try_id(cluster_id, try_index)),
        candidate_id=candidate.id, cluster_id=cluster_id,
        group_id=ids.get('group_id', constants.group_id(candidate.id)), try_index=try_index,
        object_id=obj.id, variant=obj.variant, hand=hand.name, object_mass=float(obj.mass),
        object_volume=float(obj.volume), orientation_id=int(orientation_id),
        gravity=gravity_in_object(rest), estimated_object_pose=_pose(rest),
        true_object_pose=_pose(rest), hand_pose=_pose(np.eye(4)),
        joint_names=tuple(mh.names), lift_height=lift_height(obj, cfg))
    state = {'holding': False, 'decided': False, 'place': None}
    noise = TrackingNoise(float(cfg.tracking.position_std), float(cfg.tracking.orientation_std))
    stream = None
    if record_stream:
        stream = {'tracked_poses': [], 'true_object_poses': [], 'hand_poses': [],
                  'joint_states': []}
        world.record_every = max(int(round(1.0 / (float(p.record_rate) * world.dt))), 1)
        world.recorder = _recorder(world, stream, noise, stream_rng)

    def result(cancelled=False):
        record.stamp = world.sim_time
        return TryResult(record, (world.steps - t.start_steps) * world.dt, t.steps, cancelled,
                         stream)

    def finish(reason, step, cancelled=False):
        record.score = REASONS[reason][0]
        record.reason = reason
        record.last_step = step
        return result(cancelled)

    def stop_if_cancelled():
        if not t.cancelled():
            return None
        if state['holding']:
            _release(world, t, q_open, place=True, target=state['place'])
        if state['decided']:
            return result(True)
        return finish('cancelled', t.steps[-1] if t.steps else 'NONE', cancelled=True)

    # 1: initial pose; the object rests in its stable pose and settles
    t.enter('INITIAL_POSE')
    q_init = np.asarray(arm.initial_joints, float)
    world.restore_rest(orientation_id)  # the same start whatever ran before
    world.set_arm(q_init, teleport_hand=True)
    mh.reset(q_open)
    world.set_object_pose(rest)
    settle(world, p.settle_time)
    true = world.object_pose()
    record.true_object_pose = _pose(true)
    record.gravity = gravity_in_object(true)
    if (out := stop_if_cancelled()) is not None:
        return out

    # 2: the tracker's estimate
    t.enter('ESTIMATE_POSE')
    if estimate_pose is None:
        estimate = noisy_pose(_pose(true), noise, rng).matrix()
    else:
        estimated = estimate_pose(_pose(true))
        if estimated is None:
            return finish('no_pose_estimate', 'ESTIMATE_POSE')
        estimate = estimated.matrix()
    record.estimated_object_pose = _pose(estimate)
    if (out := stop_if_cancelled()) is not None:
        return out

    # 3: candidate in the world by the estimate; reachable and clear of the table?
    t.enter('CHECK_FEASIBLE')
    grasp = noisy_matrix(estimate @ candidate.pose.matrix(), float(arm.noise_position),
                         float(arm.noise_orientation), rng)
    pregrasp = grasp @ _translate(-float(p.pregrasp_distance))
    record.hand_pose = _pose(grasp)
    reason, q_pre, q_grasp = feasible(world, kin, grasp, candidate.preshape,
                                      closed=getattr(candidate, 'closed_joints', None))
    if reason != 'ok':
        return finish(reason, 'CHECK_FEASIBLE')
    if (out := stop_if_cancelled()) is not None:
        return out

    # 4: pre-grasp (kinematic), then along the approach to the grasp pose (dynamic)
    t.enter('APPROACH')
    world.set_arm(q_pre, teleport_hand=True)
    if world.robot_touches(world.object_body, 0.0):
        return finish('collision_on_approach', 'APPROACH')
    waypoints, line_ok = kin.line(pregrasp, grasp, q_pre, float(arm.waypoint_spacing))
    touched = []

    def watch(i):
        if i % 4 == 0 and world.robot_touches(world.object_body, float(p.contact_distance)):
            touched.append(i)

    follow(world, pregrasp, grasp, waypoints, float(p.pregrasp_distance) / float(p.approach_speed),
           watch)
    settle(world, 0.05)
    moved = pose_error(true, world.object_pose())
    if moved[0] > p.moved_position or moved[1] > p.moved_angle:
        return finish('collision_on_approach' if touched else 'object_moved_before_close',
                      'APPROACH')
    reached = pose_error(world.hand_pose(), grasp)
    if not line_ok or reached[0] > arm.reach_tolerance:
        return finish('approach_failed', 'APPROACH')
    if (out := stop_if_cancelled()) is not None:
        return out

    # 5: close until every joint meets its strain threshold
    t.enter('CLOSE')
    state['holding'] = True
    state['place'] = _translate(float(p.place_margin)) @ world.target
    settings = ClosureSettings(dt=world.dt, max_time=float(p.close_max_time), settle_steps=12)
    steps, closed = close_hand(mh, q_open, settings)
    world.steps += steps
    if p.get('squeeze_after_close', True):
        keep_squeezing(mh, closed)
    at_close = world.object_pose()
    record.hand_pose = _pose(world.hand_pose())
    record.joint_positions = mh.positions()
    contacts = world.hand_contacts(at_close, float(p.contact_distance))
    record.contacts = contacts
    inverse = np.linalg.inv(at_close)
    joints, _ = hand.joint_data(world.hand_body, world.client, mh.index)
    evaluated = evaluate_contacts(obj, hand, contacts, _object_frame_joints(joints, inverse))
    record.metrics = evaluated.raw
    record.metrics_normalized = evaluated.normalized
    record.force_closure = bool(evaluated.force_closure)
    if not contacts:
        state['decided'] = True
        _release(world, t, q_open, place=False)
        return finish('no_contact_on_close', 'CLOSE')
    if (out := stop_if_cancelled()) is not None:
        return out

    # 6: lift straight up
    t.enter('LIFT')
    height = record.lift_height
    base_z = world.object_pose()[2, 3]
    start = world.target.copy()
    lifted = _translate(height) @ start
    waypoints, _ = kin.line(start, lifted, world.arm_positions(), float(arm.waypoint_spacing))
    follow(world, start, lifted, waypoints, height / float(arm.cartesian_speed))
    if not _held(world, base_z, height, p):
        state['decided'] = True
        _release(world, t, q_open, place=False)
        return finish('slipped_on_lift', 'LIFT')
    if (out := stop_if_cancelled()) is not None:
        return out

    # 7: hold for 3 s
    t.enter('HOLD')
    check = max(int(round(0.05 / world.dt)), 1)
    total = int(round(float(p.hold_time) / world.dt))
    held_steps = 0
    while held_steps < total:
        n = min(check, total - held_steps)
        world.step(n)
        if not _held(world, base_z, height, p):
            break
        held_steps += n
    record.hold_time = held_steps * world.dt
    state['decided'] = True
    if held_steps < total:
        _release(world, t, q_open, place=False)
        return finish('dropped_on_hold', 'HOLD')
    record.score, record.reason, record.last_step = 'SUCCESS', 'ok', 'HOLD'
    if (out := stop_if_cancelled()) is not None:
        return out

    # 8-10: place at the grasp pose + 2 cm, open, return
    _release(world, t, q_open, place=True, target=state['place'])
    state['holding'] = False
    if t.cancelled():
        return result(True)
    t.enter('RETURN')
    world.set_arm(q_init, teleport_hand=True)
    mh.reset(q_open)
    return finish('ok', 'RETURN')


def keep_squeezing(mh, closed):
    """Keep every joint that stalled against the object pushing with its stall torque.

    :func:`~graspq_core.closure.close_hand` leaves a stalled joint's target ``lag_tol`` ahead
    of it. Rigid bodies have no pad compliance to store the squeeze, so the first tenth of a
    millimetre the object creeps (or the contact's penetration is corrected) closes that gap
    and the grip force falls to zero during the lift. A real hand keeps its grip (the SDH
    holds its motor current; the Barrett's worm gear locks a squeezed, elastic finger), which
    a target at the joint's limit with the stall torque as force limit reproduces.

    Parameters
    ----------
    mh : MountedHand, just closed
    closed : dict, ``close_hand``'s info ('targets', 'forces': its last command; 'driving')
    """
    targets = np.array(closed['targets'], dtype=float)
    forces = np.array(closed['forces'], dtype=float)
    # held joints (the Barrett's proximal after breakaway) keep their position hold
    pushing = np.asarray(closed['driving'], bool) & (targets - mh.positions() > 0.5 * mh.lag_tol)
    targets[pushing] = mh.upper[pushing]
    hook, mh.pre_step = mh.pre_step, None  # no step follows here: the weight is not due yet
    try:
        mh.command(targets, forces)
    finally:
        mh.pre_step = hook


def _held(world, base_z, height, p):
    """The object rose with the hand and still touches it."""
    rise = world.object_pose()[2, 3] - base_z
    return rise >= float(p.held_min_rise) * height and \
        world.robot_touches(world.object_body, float(p.contact_distance), hand_only=True)


def _release(world, t, q_open, place, target=None):
    """Steps 8 (when ``place``: down to ``target``, (4, 4), the grasp pose + 2 cm) and 9 (open
    the hand). Dynamic."""
    cfg = world.cfg
    if place:
        t.enter('PLACE')
        start = world.target.copy()
        waypoints, _ = t.kin.line(start, target, world.arm_positions(),
                                  float(cfg.arm.waypoint_spacing))
        distance = float(np.linalg.norm(target[:3, 3] - start[:3, 3]))
        follow(world, start, target, waypoints, distance / float(cfg.arm.cartesian_speed))
    t.enter('OPEN')
    mh = world.mhand
    mh.command(q_open, np.full(len(q_open), 4.0 * mh.hold_torque))
    settle(world, float(cfg.protocol.open_time))
