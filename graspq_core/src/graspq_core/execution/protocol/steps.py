"""The ten steps of the lift protocol (thesis 5.5.2), one function each.

Steps 1-7 take the robot and the try's :class:`~.state.TryState` and return None to go on or the
reason code (:data:`~.reasons.REASONS`) that ends the try at that step. Steps 8-10 (place, open,
return) end every try that held; :func:`release` (8 and 9) also ends a try that failed with the
object in the hand.
"""

import numpy as np

from graspq_core.execution.arm import noisy_matrix, pose_error
from graspq_core.execution.feasibility import translate_z
from graspq_core.simulation.world import gravity_in_object
from graspq_core.metrics.adapters import evaluate_contacts
from graspq_core.types import Pose

#: s, the object may settle this long after the approach before it is checked for motion
APPROACH_SETTLE = 0.05
#: s between the held checks of the hold
HOLD_CHECK = 0.05


def lift_height(obj, cfg):
    """m: 25 cm for large objects, 15 cm otherwise (thesis step 6; values from the config)."""
    p = cfg.protocol
    return float(p.lift_height_large if obj.size_class == 'large' else p.lift_height)


def initial_pose(robot, state):
    """1: arm to its initial pose, hand open; the object rests in its stable pose and settles."""
    state.true_pose = robot.start_try(state.orientation_id, state.q_open)
    state.record.true_object_pose = Pose.from_matrix(state.true_pose)
    state.record.gravity = gravity_in_object(state.true_pose)


def estimate_pose(robot, state, estimator=None):
    """2: the tracker's estimate of the object pose (``estimator(true Pose) -> Pose or None``
    when given, e.g. a live tracker; else the robot's own)."""
    if estimator is None:
        estimate = robot.estimate_object_pose(state.true_pose, state.rng)
    else:
        estimated = estimator(Pose.from_matrix(state.true_pose))
        estimate = None if estimated is None else estimated.matrix()
    if estimate is None:
        return 'no_pose_estimate'
    state.estimate = estimate
    state.record.estimated_object_pose = Pose.from_matrix(estimate)
    return None


def check_feasible(robot, state):
    """3: the candidate in the world by the estimate, with the arm's positioning noise;
    reachable and clear of the table?"""
    arm, p = robot.cfg.arm, robot.cfg.protocol
    state.grasp = noisy_matrix(state.estimate @ state.candidate.pose.matrix(),
                               float(arm.noise_position), float(arm.noise_orientation), state.rng)
    state.pregrasp = state.grasp @ translate_z(-float(p.pregrasp_distance))
    state.record.hand_pose = Pose.from_matrix(state.grasp)
    reason, state.q_pre, state.q_grasp = robot.check_feasible(
        state.grasp, state.candidate.preshape, lift=state.record.lift_height)
    return None if reason == 'ok' else reason


def approach(robot, state):
    """4: to the pre-grasp (through free space), then along the approach axis to the grasp pose.
    Touching the object on the way, the object moving, or ending off the grasp pose: Not valid."""
    arm, p = robot.cfg.arm, robot.cfg.protocol
    robot.move_joints(state.q_pre)
    if robot.touches('object', 0.0):
        return 'collision_on_approach'
    touched = []

    def watch(i):
        if i % 4 == 0 and robot.touches('object', float(p.contact_distance)):
            touched.append(i)

    line_ok = robot.move_line(state.pregrasp, state.grasp,
                              float(p.pregrasp_distance) / float(p.approach_speed), watch,
                              seed=state.q_pre)
    robot.wait(APPROACH_SETTLE)
    moved = pose_error(state.true_pose, robot.object_pose())
    if moved[0] > p.moved_position or moved[1] > p.moved_angle:
        return 'collision_on_approach' if touched else 'object_moved_before_close'
    reached = pose_error(robot.hand_pose(), state.grasp)
    if not line_ok or reached[0] > arm.reach_tolerance:
        return 'approach_failed'
    return None


def close(robot, state):
    """5: close until every joint meets its strain threshold; read the grasp and its metrics."""
    p = robot.cfg.protocol
    state.holding = True
    state.place_target = translate_z(float(p.place_margin)) @ robot.hand_target()
    robot.close_hand(state.q_open, float(p.close_max_time))
    at_close = robot.object_pose()
    record = state.record
    # the experimental grasp is the grasp as closed: hand and object where they are now (the
    # object may have moved while the fingers closed), contacts in the object frame now
    record.true_object_pose = Pose.from_matrix(at_close)
    record.hand_pose = Pose.from_matrix(robot.hand_pose())
    contacts, joints, record.joint_positions = robot.grasp_state(at_close)
    record.contacts = contacts
    evaluated = evaluate_contacts(robot.obj, robot.hand, contacts, joints)
    record.metrics = evaluated.raw
    record.metrics_normalized = evaluated.normalized
    record.force_closure = bool(evaluated.force_closure)
    return None if contacts else 'no_contact_on_close'


def lift(robot, state):
    """6: straight up by the lift height; the object must come up with the hand."""
    height = state.record.lift_height
    state.lift_base_z = robot.object_pose()[2, 3]
    start = robot.hand_target()
    # pre-multiplied: the translation is along the world's z, straight up
    robot.move_line(start, translate_z(height) @ start,
                    height / float(robot.cfg.arm.cartesian_speed))
    return None if held(robot, state) else 'slipped_on_lift'


def hold(robot, state):
    """7: hold for ``protocol.hold_time``, checking every :data:`HOLD_CHECK` s."""
    dt = robot.cfg.physics.timestep
    check = max(int(round(HOLD_CHECK / dt)), 1)
    total = int(round(float(robot.cfg.protocol.hold_time) / dt))
    held_steps = 0
    while held_steps < total:
        n = min(check, total - held_steps)
        robot.wait(n * dt)
        if not held(robot, state):
            break
        held_steps += n
    state.record.hold_time = held_steps * dt
    state.decided = True
    return None if held_steps >= total else 'dropped_on_hold'


#: world directions of the disturbance, in turn
DISTURB_DIRECTIONS = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1],
                               [0, 0, -1]], dtype=float)


def disturb(robot, state):
    """Optional, after 7 (``protocol.disturbance.enabled``): a force of ``force_factor`` x m g
    on the object's centre of mass along each world axis in turn, ``duration`` s each, as the
    grasp benchmarks that push in six directions do; the object must stay held throughout."""
    d = robot.cfg.protocol.disturbance
    dt = robot.cfg.physics.timestep
    magnitude = float(d.force_factor) * float(robot.cfg.physics.gravity) * state.record.object_mass
    check = max(int(round(HOLD_CHECK / dt)), 1)
    total = int(round(float(d.duration) / dt))
    try:
        for direction in DISTURB_DIRECTIONS:
            robot.push_object(magnitude * direction)
            done = 0
            while done < total:
                n = min(check, total - done)
                robot.wait(n * dt)
                if not held(robot, state):
                    return 'dropped_on_disturbance'
                done += n
    finally:
        robot.push_object(np.zeros(3))
    return None


def held(robot, state):
    """The object rose with the hand by ``protocol.held_min_rise`` of the lift and still touches
    the hand."""
    p = robot.cfg.protocol
    rise = robot.object_pose()[2, 3] - state.lift_base_z
    return rise >= float(p.held_min_rise) * state.record.lift_height and \
        robot.touches('object', float(p.contact_distance), hand_only=True)


def release(robot, state, enter, place):
    """8 (when ``place``: down to the grasp pose + ``protocol.place_margin``) and 9 (open the
    hand). ``enter(name)`` announces each step."""
    cfg = robot.cfg
    if place:
        enter('PLACE')
        start = robot.hand_target()
        target = state.place_target
        distance = float(np.linalg.norm(target[:3, 3] - start[:3, 3]))
        robot.move_line(start, target, distance / float(cfg.arm.cartesian_speed))
    enter('OPEN')
    robot.open_hand(state.q_open, float(cfg.protocol.open_time))
    state.holding = False


def return_home(robot, state):
    """10: the arm back to its initial pose, the hand open."""
    robot.move_joints(np.asarray(robot.cfg.arm.initial_joints, float))
    robot.set_hand(state.q_open)
