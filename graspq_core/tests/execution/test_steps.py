"""Steps of the lift protocol, each run on its own against the simulated robot."""

import numpy as np
import pytest

from graspq_core.execution.handmade import top_down_candidate, upright_orientation
from graspq_core.execution.protocol import TryState, steps
from graspq_core.execution.robot import Robot
from graspq_core.execution.sim_robot import SimRobot
from graspq_core.types import ExperimentalGrasp, Pose


@pytest.fixture(scope='module')
def setup(scenes):
    scene = scenes('box', 'light')
    robot = SimRobot(scene.world, scene.kin)
    orientation = upright_orientation(scene.obj)
    return robot, top_down_candidate(scene.world, orientation, standoff=0.01), orientation


def _state(robot, candidate, orientation, seed=0):
    record = ExperimentalGrasp(
        try_id='t', candidate_id=candidate.id, cluster_id='c', group_id='g', try_index=0,
        object_id=robot.obj.id, variant=robot.obj.variant, hand=robot.hand.name,
        object_mass=robot.obj.mass, object_volume=robot.obj.volume, orientation_id=orientation,
        gravity=np.zeros(3), estimated_object_pose=Pose.identity(),
        true_object_pose=Pose.identity(), hand_pose=Pose.identity(),
        lift_height=steps.lift_height(robot.obj, robot.cfg))
    return TryState(record=record, candidate=candidate, orientation_id=orientation, try_index=0,
                    rng=np.random.default_rng(seed),
                    q_open=robot.open_configuration(candidate.preshape))


def test_the_simulated_robot_implements_the_whole_interface():
    abstract = {name for name, value in vars(Robot).items()
                if getattr(value, '__isabstractmethod__', False)}
    assert abstract and not (abstract - set(dir(SimRobot)))
    assert not getattr(SimRobot, '__abstractmethods__', set())


def test_initial_pose_rests_the_object_upright(setup):
    robot, candidate, orientation = setup
    state = _state(robot, candidate, orientation)
    assert steps.initial_pose(robot, state) is None
    assert np.allclose(state.record.gravity, [0, 0, -1], atol=0.02)
    assert not robot.touches('object', 0.002, hand_only=True)


def test_estimate_pose_without_an_estimate_is_not_valid(setup):
    robot, candidate, orientation = setup
    state = _state(robot, candidate, orientation)
    steps.initial_pose(robot, state)
    assert steps.estimate_pose(robot, state, estimator=lambda truth: None) == 'no_pose_estimate'
    assert steps.estimate_pose(robot, state) is None
    assert 0 < np.linalg.norm(state.estimate[:3, 3] - state.true_pose[:3, 3]) < 0.03


def test_check_feasible_refuses_a_grasp_out_of_reach(setup):
    robot, candidate, orientation = setup
    state = _state(robot, candidate, orientation)
    steps.initial_pose(robot, state)
    state.estimate = state.true_pose.copy()
    assert steps.check_feasible(robot, state) is None
    assert state.q_pre is not None and state.q_grasp is not None
    state.estimate[:3, 3] += [3.0, 0.0, 0.0]   # the object 3 m further away
    assert steps.check_feasible(robot, state) == 'ik_failed'


def test_lift_without_a_grasp_slips(setup):
    robot, candidate, orientation = setup
    state = _state(robot, candidate, orientation)
    steps.initial_pose(robot, state)
    state.estimate = state.true_pose
    assert steps.check_feasible(robot, state) is None
    robot.move_joints(state.q_pre)   # the open hand 8 cm above the box: nothing to lift
    assert steps.lift(robot, state) == 'slipped_on_lift'


def test_a_post_closure_verdict_releases_instead_of_lifting(scenes):
    from graspq_core.execution.protocol import run_try
    scene = scenes('box', 'light')
    orientation = upright_orientation(scene.obj)
    candidate = top_down_candidate(scene.world, orientation, standoff=0.01)
    seen, closed = [], []
    result = run_try(scene.world, scene.kin, candidate, orientation, np.random.default_rng(0),
                     on_step=lambda s, i: seen.append(s), record_stream=False,
                     after_close=lambda record: closed.append(record.contacts) or True)
    assert closed and closed[0]            # called once, with the contacts of the closed hand
    assert (result.record.score, result.record.reason) == ('UNKNOWN', 'predicted_to_fail')
    assert seen[-2:] == ['CLOSE', 'OPEN'] and 'LIFT' not in seen
    assert result.record.last_step == 'CLOSE' and np.isfinite(result.record.metrics['QA1'])
