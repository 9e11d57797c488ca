"""The ten-step lift protocol of thesis 5.5.2: one try of a candidate, against a robot.

Steps (``constants.PROTOCOL_STEPS``): INITIAL_POSE, ESTIMATE_POSE, CHECK_FEASIBLE, APPROACH,
CLOSE, LIFT, HOLD, (DISTURB, optional: ``protocol.disturbance``), PLACE, OPEN, RETURN, one
function each in :mod:`.steps`. Every try ends with a
score (SUCCESS, FAIL, or UNKNOWN = Not valid), the step its outcome was decided at (``last_step``;
RETURN for a try that ran through) and a reason code from :data:`REASONS`. The steps talk to a
:class:`~graspq_core.execution.robot.Robot`; :func:`run_try` runs them on the simulated one.
"""

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from graspq_core import constants
from graspq_core.errors import InputError
from graspq_core.execution.feasibility import feasible
from graspq_core.execution.protocol import steps
from graspq_core.execution.protocol.reasons import REASONS
from graspq_core.execution.robot import Robot, RobotFault
from graspq_core.execution.protocol.state import TryResult, TryState
from graspq_core.execution.protocol.steps import lift_height
from graspq_core.execution.sim_robot import SimRobot
from graspq_core.types import ExperimentalGrasp, Pose

if TYPE_CHECKING:
    from graspq_core.candidates import Candidate
    from graspq_core.execution.arm import ArmKinematics
    from graspq_core.simulation.world import World

__all__ = ['REASONS', 'TryResult', 'TryState', 'feasible', 'lift_height',
           'run_protocol', 'run_try']

#: the callbacks of :func:`run_protocol` (see its parameters)
OnStep = Callable[[str, int], object]
EstimatePose = Callable[[Pose], 'Pose | None']
AfterClose = Callable[[ExperimentalGrasp], 'bool | None']
Verdict = Callable[[ExperimentalGrasp], 'str | None']

#: Steps 1-7 in order: (name, function); a function's reason code ends the try.
# ESTIMATE_POSE also takes the estimator (see _run)
SCORED_STEPS: tuple[tuple[str, Callable[..., str]], ...] = (
                ('INITIAL_POSE', steps.initial_pose), ('ESTIMATE_POSE', steps.estimate_pose),
                ('CHECK_FEASIBLE', steps.check_feasible), ('APPROACH', steps.approach),
                ('CLOSE', steps.close), ('LIFT', steps.lift), ('HOLD', steps.hold))


def run_try(world: 'World', kin: 'ArmKinematics', candidate: 'Candidate', orientation_id: int = 0,
            rng: np.random.Generator | None = None, try_index: int = 0,
            ids: dict[str, str] | None = None, on_step: OnStep | None = None,
            cancel: Callable[[], bool] | None = None, record_stream: bool = True,
            estimate_pose: EstimatePose | None = None, after_close: AfterClose | None = None,
            verdict: Verdict | None = None) -> TryResult:
    """Run the ten-step protocol once in the simulated world.

    Parameters
    ----------
    world : simulation.world.World
    kin : execution.arm.ArmKinematics of the same robot
    candidate, orientation_id, rng, try_index, ids, on_step, cancel, record_stream,
    estimate_pose, after_close, verdict : as :func:`run_protocol`

    Returns
    -------
    TryResult
    """
    return run_protocol(SimRobot(world, kin), candidate, orientation_id, rng, try_index, ids,
                        on_step, cancel, record_stream, estimate_pose, after_close, verdict)


def run_protocol(robot: Robot, candidate: 'Candidate', orientation_id: int = 0,
                 rng: np.random.Generator | None = None, try_index: int = 0,
                 ids: dict[str, str] | None = None, on_step: OnStep | None = None,
                 cancel: Callable[[], bool] | None = None, record_stream: bool = True,
                 estimate_pose: EstimatePose | None = None, after_close: AfterClose | None = None,
                 verdict: Verdict | None = None) -> TryResult:
    """Run the ten-step protocol once on a robot.

    Parameters
    ----------
    robot : execution.robot.Robot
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
        frame), e.g. from a live tracker; None (the default) uses the robot's tracker. A callable
        returning None makes the try Not valid (``no_pose_estimate``)
    after_close : callable(ExperimentalGrasp) -> bool or None, called after step 5 with the
        grasp as closed (contacts, joints, metrics); True releases the object instead of lifting
        it and ends the try Not valid (``predicted_to_fail``): the post-closure model saving
        robot time
    verdict : callable(ExperimentalGrasp) -> 'SUCCESS' | 'FAIL' | 'UNKNOWN' | None, or None:
        the operator's verdict, asked when the outcome is judged (after the hold, or when the
        object is lost on the lift or the hold); a verdict whose score differs from the judgement
        overrules it (``operator_success``, ``operator_fail``, ``operator_not_valid``); None (no
        verdict in time) keeps the judgement

    Returns
    -------
    TryResult
    """
    rng = np.random.default_rng() if rng is None else rng
    stream_rng = np.random.default_rng(rng.integers(2 ** 63))
    state = _new_state(robot, candidate, orientation_id, rng, try_index, ids)
    stream = None
    if record_stream:
        stream = robot.start_stream(float(robot.cfg.protocol.record_rate), stream_rng)
    try:
        return _run(robot, state, on_step, cancel, estimate_pose, stream, after_close, verdict)
    finally:
        robot.stop_stream()


def _new_state(robot, candidate, orientation_id, rng, try_index, ids):
    obj, hand = robot.obj, robot.hand
    ids = dict(ids or {})
    cluster_id = ids.get('cluster_id', constants.cluster_id(candidate.id, orientation_id,
                                                           obj.variant))
    rest = robot.expected_object_pose(orientation_id)
    record = ExperimentalGrasp(
        try_id=ids.get('try_id', constants.try_id(cluster_id, try_index)),
        candidate_id=candidate.id, cluster_id=cluster_id,
        group_id=ids.get('group_id', constants.group_id(candidate.id)), try_index=try_index,
        object_id=obj.id, variant=obj.variant, hand=hand.name, object_mass=float(obj.mass),
        object_volume=float(obj.volume), orientation_id=int(orientation_id),
        gravity=steps.gravity_in_object(rest), estimated_object_pose=Pose.from_matrix(rest),
        true_object_pose=Pose.from_matrix(rest), hand_pose=Pose.from_matrix(np.eye(4)),
        joint_names=tuple(robot.joint_names), lift_height=lift_height(obj, robot.cfg))
    return TryState(record=record, candidate=candidate, orientation_id=int(orientation_id),
                    try_index=try_index, rng=rng, q_open=robot.open_configuration(
                        candidate.preshape), start_clock=robot.clock)


def _disturbance_on(cfg):
    d = getattr(cfg.protocol, 'disturbance', None)
    return bool(d is not None and d.enabled)


#: steps whose failure is a judgement of the hold (an operator may overrule it)
JUDGED = ('LIFT', 'HOLD', 'DISTURB')
#: the reason an operator's verdict gives a try whose score it changes
OVERRULED = {'SUCCESS': 'operator_success', 'FAIL': 'operator_fail',
             'UNKNOWN': 'operator_not_valid'}


def _overrule(verdict, record, reason):
    """The reason after the operator's verdict on a try judged ``reason``."""
    if verdict is None:
        return reason
    said = verdict(record)
    if said is None or said == REASONS[reason][0]:
        return reason
    if said not in OVERRULED:
        raise InputError(f"a verdict is 'SUCCESS', 'FAIL' or 'UNKNOWN', not {said!r}")
    return OVERRULED[said]


def _run(robot, state, on_step, cancel, estimate_pose, stream, after_close=None, verdict=None):
    record = state.record

    def enter(name):
        state.steps.append(name)
        if on_step is not None:
            on_step(name, state.try_index)

    def result(cancelled=False):
        record.stamp = robot.clock
        return TryResult(record, robot.clock - state.start_clock, state.steps, cancelled,
                         stream)

    def finish(reason, step, cancelled=False):
        record.score = REASONS[reason][0]
        record.reason = reason
        record.last_step = step
        return result(cancelled)

    for name, step in SCORED_STEPS:
        enter(name)
        try:
            reason = step(robot, state, estimate_pose) if name == 'ESTIMATE_POSE' else \
                step(robot, state)
        except RobotFault as fault:
            # a robot that stopped reporting cannot be trusted to place the object: stop the
            # arm, open the hand, and score nothing
            robot.halt()
            state.holding = False
            finished = finish(fault.reason, name)
            finished.fault = str(fault)
            return finished
        if reason is not None:
            if name in JUDGED:
                reason = _overrule(verdict, record, reason)
            if state.holding:  # failed with the object in the hand: let it go
                state.decided = True
                steps.release(robot, state, enter, place=False)
            return finish(reason, name)
        if name == 'CLOSE' and after_close is not None and after_close(record):
            steps.release(robot, state, enter, place=False)
            return finish('predicted_to_fail', name)
        if name == 'HOLD' and _disturbance_on(robot.cfg):
            enter('DISTURB')
            reason = steps.disturb(robot, state)
            if reason is not None:
                reason = _overrule(verdict, record, reason)
                steps.release(robot, state, enter, place=False)
                return finish(reason, 'DISTURB')
            name = 'DISTURB'
        if name in ('HOLD', 'DISTURB'):
            record.score, record.reason, record.last_step = 'SUCCESS', 'ok', name
            reason = _overrule(verdict, record, 'ok')
            if reason != 'ok':
                steps.release(robot, state, enter, place=False)
                return finish(reason, name)
        if cancel is not None and cancel():
            if state.holding:
                steps.release(robot, state, enter, place=True)
            if state.decided:
                return result(True)
            return finish('cancelled', state.steps[-1], cancelled=True)
    try:
        steps.release(robot, state, enter, place=True)
        if cancel is not None and cancel():
            return result(True)
        enter('RETURN')
        steps.return_home(robot, state)
    except RobotFault as fault:
        # the score was decided at HOLD; only putting the object down failed
        robot.halt()
        finished = result()
        finished.fault = str(fault)
        return finished
    return finish('ok', 'RETURN')
