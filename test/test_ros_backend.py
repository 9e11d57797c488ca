"""The executor's ``ros`` backend end to end: grasp_executor drives sim_driver (graspq's pybullet
robot behind JointTrajectory / JointState topics), each in its own process under
``graspq up --backend ros``; the tracker without noise and the arm without positioning noise, so
the outcome of a try is the grasp's, and the same as the ``sim`` backend's.
"""

import os

import numpy as np
import pytest

from conftest import (ActionCaller, Client, execute, graspq_exe, HAND, OBJECT, Process,
                      wait_for)

rclpy = pytest.importorskip('rclpy')
from graspq_msgs.action import ExecuteGrasp  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

pytestmark = pytest.mark.ros
NAMESPACE = '/rosb'


def noise_free_candidates():
    """Top-down grasps of the bottle, by name: centred (the arm reaches it and it holds) and
    15 cm above the bottle (beyond the arm's reach with the lift: ik_failed). Marginal grasps
    are left to ``graspq bench ros-backend``: a fingertip on the rim tips the bottle one way or
    the other, and the reason then differs between any two simulations."""
    from graspq_core.execution.handmade import top_down_candidate
    from graspq_core.objects import load_object
    from graspq_core.simulation.world import World
    world = World.create(load_object(OBJECT, variant='light'), HAND)
    try:
        return {'top-down': top_down_candidate(world, candidate_id='top-down'),
                'out-of-reach': top_down_candidate(world, standoff=0.15,
                                                   candidate_id='out-of-reach')}
    finally:
        world.close()


def sim_outcome(candidate):
    """(score, reason) of one noise-free try of ``candidate`` on the sim backend."""
    from graspq_core.execution.arm import ArmKinematics
    from graspq_core.execution.protocol import run_protocol
    from graspq_core.execution.sim_robot import SimRobot
    from graspq_core.objects import load_object
    from graspq_core.simulation.world import World
    world = World.create(load_object(OBJECT, variant='light'), HAND,
                         {'arm': {'noise_position': 0.0, 'noise_orientation': 0.0}})
    kin = ArmKinematics(world.urdf_path, world.cfg.arm)
    try:
        record = run_protocol(SimRobot(world, kin), candidate, 0, np.random.default_rng(0),
                              estimate_pose=lambda truth: truth, record_stream=False).record
        return record.score, record.reason
    finally:
        kin.close()
        world.close()


@pytest.fixture(scope='module')
def rosb(tmp_path_factory, ros_env):
    tmp = tmp_path_factory.mktemp('rosb')
    argv = [graspq_exe(), 'up', '--backend', 'ros', '--namespace', NAMESPACE,
            '--nodes', 'object_tracker,grasp_executor', '--log-dir', str(tmp / 'logs'),
            '-p', 'object_tracker:position_noise:=0.0',
            '-p', 'object_tracker:orientation_noise:=0.0',
            '-p', f'grasp_executor:bag_dir:={tmp / "bags"}',
            '-p', f'grasp_executor:object_id:={OBJECT}', '-p', f'grasp_executor:hand:={HAND}',
            # the operator has 2 s to overrule each judged try (test_the_operator...)
            '-p', 'grasp_executor:operator_verdict:=true',
            '-p', 'grasp_executor:verdict_timeout:=2.0']
    proc = Process(argv, str(tmp / 'up.log'), env=ros_env)
    client = Client('rosb_test', single_threaded=True)
    action = ActionCaller(ExecuteGrasp, f'{NAMESPACE}/execute_grasp')
    info = {'node': client.node, 'action': action, 'tmp': tmp, 'proc': proc}
    try:
        assert action.wait_for_server(90), proc.output()
        joints = []
        sub = client.node.create_subscription(JointState, '/joint_states', joints.append, 10)
        assert wait_for(lambda: joints, 60), proc.output()
        client.node.destroy_subscription(sub)
        yield info
    finally:
        action.close()
        client.close()
        code = proc.stop(30)
    assert code == 0, proc.output()


def goal_of(candidate, tries=1):
    from graspq_nodes.conversions import candidate_to_msg
    return ExecuteGrasp.Goal(candidate=candidate_to_msg(candidate), variant='light',
                             min_tries=tries, max_tries=tries)


def set_driver_parameter(node, name, value):
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters

    from conftest import call
    v = ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=bool(value))
    answer = call(node, SetParameters, f'{NAMESPACE}/sim_driver/set_parameters',
                  SetParameters.Request(parameters=[Parameter(name=name, value=v)]), 30)
    assert answer.results[0].successful, answer.results[0].reason


@pytest.mark.parametrize('name', ['top-down', 'out-of-reach'])
def test_the_ros_backend_scores_a_grasp_as_the_sim_backend_does(rosb, name):
    candidate = noise_free_candidates()[name]
    expected = sim_outcome(candidate)
    feedback = []
    result = execute(rosb, goal_of(candidate), feedback=feedback, timeout=300)
    # a goal with no valid try falls short of its one valid try, and says so
    assert result.success == (expected[0] != 'UNKNOWN'), (result.message, expected)
    assert result.success or result.message.startswith('fell short'), result.message
    # a Not valid try is tried again (at most 3 times): each ends as the sim backend's did
    assert result.tries and all(t.reason == expected[1] for t in result.tries), \
        ([t.reason for t in result.tries], expected)              # the reason fixes the score
    try_ = result.tries[0]
    first = [f.step.value for f in feedback if f.try_index == 0]
    steps = sorted(set(first))
    assert first == sorted(first)
    # every step in order; a try the arm cannot reach ends at CHECK_FEASIBLE. rclpy's action
    # client may drop the feedback sent just before the result (test_interfaces says why), so a
    # goal's very last step may be missing
    full = list(range(1, 11)) if expected[1] == 'ok' else [1, 2, 3]
    last_try = len(result.tries) == 1
    assert steps == full or (last_try and steps == full[:-1]), steps
    assert bool(try_.contacts) == (expected[1] == 'ok') and try_.joints.name
    metadata = open(os.path.join(result.bag_path, 'metadata.yaml')).read()
    assert 'graspq_backend: ros' in metadata


def test_joint_states_that_stop_mid_try_end_it_not_valid_and_the_next_goal_runs(rosb):
    candidate = noise_free_candidates()['top-down']
    node = rosb['node']
    paused = []

    def pause_at_hold():
        if not paused and rosb.get('feedback') and rosb['feedback'][-1].step.value == 7:
            set_driver_parameter(node, 'publish_joint_states', False)
            paused.append(True)
        return False

    rosb['feedback'] = []
    handle = rosb['action'].send(goal_of(candidate), rosb['feedback'], 30)
    assert handle is not None and handle.accepted
    result_future = handle.get_result_async()
    assert rosb['action'].until(lambda: pause_at_hold() or result_future.done(), 300)
    set_driver_parameter(node, 'publish_joint_states', True)
    result = result_future.result().result
    assert paused and result.tries, result.message
    assert result.tries[0].reason == 'robot_timeout', [t.reason for t in result.tries]
    again = execute(rosb, goal_of(candidate), timeout=300)
    assert again.success and again.tries[-1].reason == 'ok', again.message


def test_cancel_mid_lift_opens_the_hand(rosb):
    candidate = noise_free_candidates()['top-down']
    feedback = []
    result = execute(rosb, goal_of(candidate), feedback=feedback,
                     cancel_when=lambda: any(f.step.value == 6 for f in feedback), timeout=300)
    assert rosb['last_status'] == 5, result.message  # CANCELED
    steps = [f.step.value for f in feedback]
    # no RETURN; the release is read off the joint states below (the feedback of OPEN, sent
    # just before the result, may be dropped by rclpy's action client)
    assert 10 not in steps, steps
    joints = []
    sub = rosb['node'].create_subscription(JointState, '/joint_states', joints.append, 10)
    assert wait_for(lambda: joints, 10)
    rosb['node'].destroy_subscription(sub)
    from graspq_core.hands import load_hand
    hand = load_hand(HAND)
    index = {n: i for i, n in enumerate(joints[-1].name)}
    opened = [joints[-1].position[index[n]] for n in hand.joint_names if 'med' in n]
    assert opened and max(opened) < 0.3, opened   # the closing joints are back near open


def test_the_operator_overrules_a_held_try_and_a_verdict_nobody_asked_for_is_refused(rosb):
    from conftest import call
    from graspq_msgs.msg import GraspOutcome
    from graspq_msgs.srv import TryVerdict
    node, action = rosb['node'], rosb['action']
    fail = TryVerdict.Request(score=GraspOutcome(value=GraspOutcome.FAIL), note='it slid')
    early = call(node, TryVerdict, f'{NAMESPACE}/try_verdict', fail, 30)
    assert not early.success and early.message == 'no try is waiting for a verdict'
    feedback = []
    handle = action.send(goal_of(noise_free_candidates()['top-down']), feedback, 30)
    assert handle is not None and handle.accepted
    assert action.until(lambda: any(f.step.value == 7 for f in feedback), 120), \
        [(f.try_index, f.step.value) for f in feedback]   # HOLD
    said = None
    for _ in range(100):   # the verdict is asked once the 3 s hold is over
        said = call(node, TryVerdict, f'{NAMESPACE}/try_verdict', fail, 30)
        if said.success:
            break
        action.until(lambda: False, 0.05)
    assert said.success and said.message.endswith('FAIL'), said.message
    result_future = handle.get_result_async()
    assert action.until(result_future.done, 120)
    (try_,) = result_future.result().result.tries
    assert (try_.score.value, try_.reason) == (GraspOutcome.FAIL, 'operator_fail')
    assert try_.last_step.value == 7
