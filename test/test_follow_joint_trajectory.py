"""The ros backend through control_msgs/action/FollowJointTrajectory, over real processes:
grasp_executor drives sim_driver's action servers (``graspq up --backend ros``); what the
controller says of a goal ends the try Not valid with its own reason: rejected, aborted,
cancelled by someone else, goal tolerance violated (sim_driver's ``trajectory_fault`` injects
the first three causes; the cancel comes from another client, as an operator's stop would)."""

import threading

import pytest

from conftest import ActionCaller, call, Client, execute, graspq_exe, HAND, OBJECT, Process, \
    wait_for

rclpy = pytest.importorskip('rclpy')
from action_msgs.srv import CancelGoal  # noqa: E402
from graspq_msgs.action import ExecuteGrasp  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

pytestmark = pytest.mark.ros
NAMESPACE = '/fjt'
ARM_ACTION = '/arm_controller/follow_joint_trajectory'


@pytest.fixture(scope='module')
def fjt(tmp_path_factory, ros_env):
    tmp = tmp_path_factory.mktemp('fjt')
    argv = [graspq_exe(), 'up', '--backend', 'ros', '--namespace', NAMESPACE,
            '--nodes', 'object_tracker,grasp_executor', '--log-dir', str(tmp / 'logs'),
            '-p', 'object_tracker:position_noise:=0.0',
            '-p', 'object_tracker:orientation_noise:=0.0',
            '-p', f'grasp_executor:bag_dir:={tmp / "bags"}',
            '-p', f'grasp_executor:object_id:={OBJECT}', '-p', f'grasp_executor:hand:={HAND}',
            '-p', 'grasp_executor:trajectory_interface:=action',
            '-p', 'grasp_executor:motion_timeout:=1.0']
    proc = Process(argv, str(tmp / 'up.log'), env=ros_env)
    client = Client('fjt_test', single_threaded=True)
    action = ActionCaller(ExecuteGrasp, f'{NAMESPACE}/execute_grasp')
    info = {'node': client.node, 'action': action, 'proc': proc, 'tmp': tmp}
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


def set_fault(node, value):
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters
    v = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=value)
    answer = call(node, SetParameters, f'{NAMESPACE}/sim_driver/set_parameters',
                  SetParameters.Request(parameters=[Parameter(name='trajectory_fault',
                                                              value=v)]), 30)
    assert answer.results[0].successful, answer.results[0].reason


def one_try():
    from conftest import top_down_goal
    return top_down_goal(min_tries=1, max_tries=1)


def logs(fjt):
    return ''.join(open(p).read() for p in (fjt['tmp'] / 'logs').glob('*.log'))


@pytest.mark.parametrize('fault, reason', [('reject', 'trajectory_rejected'),
                                           ('abort', 'trajectory_aborted'),
                                           ('stall', 'goal_tolerance_violated')])
def test_what_the_controller_says_ends_the_try_with_its_reason(fjt, fault, reason):
    set_fault(fjt['node'], fault)
    try:
        result = execute(fjt, one_try(), timeout=120)
    finally:
        set_fault(fjt['node'], '')
    # no valid try: the goal says it fell short, with the tries it made
    assert not result.success and 'fell short' in result.message and result.tries, result.message
    assert {t.reason for t in result.tries} == {reason}, [t.reason for t in result.tries]
    assert all(t.score.value == 0 for t in result.tries)   # UNKNOWN: Not valid
    # the executor said why, with the controller's own words
    if fault == 'stall':
        assert 'from its goal' in logs(fjt)


def test_a_goal_cancelled_by_someone_else_ends_the_try_not_valid(fjt):
    stop = threading.Event()
    cancels = []

    def operator_stop():
        # CancelGoal with a zero goal id and stamp cancels every goal of the arm's controller
        other = Client('operator_stop')
        try:
            cancel = other.node.create_client(CancelGoal, f'{ARM_ACTION}/_action/cancel_goal')
            assert cancel.wait_for_service(timeout_sec=30)
            while not stop.wait(0.1):
                future = cancel.call_async(CancelGoal.Request())
                if wait_for(future.done, 5) and future.result().goals_canceling:
                    cancels.append(future.result())
        finally:
            other.close()

    thread = threading.Thread(target=operator_stop, daemon=True)
    thread.start()
    try:
        result = execute(fjt, one_try(), timeout=120)
    finally:
        stop.set()
        thread.join(10)
    assert cancels, 'no arm goal was cancelled'
    assert not result.success and 'fell short' in result.message and result.tries, result.message
    assert {t.reason for t in result.tries} == {'trajectory_cancelled'}, \
        [t.reason for t in result.tries]
    # and the next goal runs through the action again
    again = execute(fjt, one_try(), timeout=300)
    assert again.success and again.tries[-1].reason == 'ok', \
        (again.message, [t.reason for t in again.tries])
