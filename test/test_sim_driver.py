"""sim_driver as a real process: joint states and clock, arm and hand commands, place_object,
the publish_joint_states fault switch, and a bad parameter at start-up."""

import os
import time

import pytest

from conftest import call, Client, Process, wait_for

rclpy = pytest.importorskip('rclpy')
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue  # noqa: E402
from rcl_interfaces.srv import SetParameters  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64MultiArray  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint  # noqa: E402

pytestmark = pytest.mark.ros

ARM = [f'lbr_iiwa_joint_{i}' for i in range(1, 8)]
HAND = ['f1_spread', 'f1_med_joint', 'f1_dist_joint', 'f2_spread', 'f2_med_joint',
        'f2_dist_joint', 'f3_med_joint', 'f3_dist_joint']
NS = '/graspq'


def _exe():
    from graspq_core.cli.run import find_executable
    return find_executable('graspq_nodes', 'sim_driver')


def _seconds(stamp):
    return stamp.sec + 1e-9 * stamp.nanosec


class Driver:
    """The driver process and a client node that records what it publishes."""

    def __init__(self, tmp):
        self.proc = Process([_exe(), '--ros-args', '-r', f'__ns:={NS}'],
                            str(tmp / 'sim_driver.log'), env=dict(os.environ))
        self.client = Client('sim_driver_test', single_threaded=True)
        node = self.client.node
        self.states, self.clocks = [], []
        node.create_subscription(JointState, '/joint_states', self.states.append, 10)
        node.create_subscription(Clock, '/clock', self.clocks.append, 10)
        self.arm = node.create_publisher(JointTrajectory, '/arm_controller/joint_trajectory', 10)
        self.hand = node.create_publisher(JointTrajectory, '/hand_controller/joint_trajectory', 10)
        self.forward = node.create_publisher(Float64MultiArray, '/hand_controller/commands', 10)

    def last(self):
        return self.states[-1] if self.states else None

    def position(self, name):
        msg = self.last()
        return msg.position[list(msg.name).index(name)]

    def wait_driver_time(self, seconds):
        """Wait until a joint state ``seconds`` of driver time after the latest one arrives."""
        start = _seconds(self.last().header.stamp)
        assert wait_for(lambda: _seconds(self.last().header.stamp) >= start + seconds,
                        20 + 3 * seconds), self.proc.output()

    def set_param(self, name, value):
        if isinstance(value, bool):
            v = ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=value)
        else:
            v = ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=value)
        req = SetParameters.Request(parameters=[Parameter(name=name, value=v)])
        return call(self.client.node, SetParameters, f'{NS}/sim_driver/set_parameters',
                    req, 10).results[0]


@pytest.fixture(scope='module')
def driver(tmp_path_factory, ros_env):
    d = Driver(tmp_path_factory.mktemp('sim_driver'))
    try:
        assert wait_for(lambda: len(d.states) >= 5, 60), d.proc.output()
        assert wait_for(lambda: d.arm.get_subscription_count() and d.hand.get_subscription_count()
                        and d.forward.get_subscription_count(), 20)
        yield d
    finally:
        d.client.close()
        code = d.proc.stop()
    assert code == 0, d.proc.output()


def trajectory(names, *points):
    """JointTrajectory from (positions, time_from_start s[, effort]) tuples."""
    msg = JointTrajectory(joint_names=list(names))
    for p in points:
        positions, t = p[0], p[1]
        point = JointTrajectoryPoint(positions=[float(v) for v in positions])
        point.time_from_start.sec = int(t)
        point.time_from_start.nanosec = int(round((t - int(t)) * 1e9))
        if len(p) > 2:
            point.effort = [float(v) for v in p[2]]
        msg.points.append(point)
    return msg


def test_joint_states_and_clock(driver):
    start = len(driver.states)
    assert wait_for(lambda: len(driver.states) >= start + 20, 10)
    msgs = driver.states[start:start + 20]
    for m in msgs:
        assert list(m.name) == ARM + HAND
        assert len(m.position) == len(m.velocity) == len(m.effort) == 15
    stamps = [_seconds(m.header.stamp) for m in msgs]
    assert all(b > a for a, b in zip(stamps, stamps[1:]))
    # 2 steps of 1/240 s per tick at 120 Hz (a subscriber that lags may miss some ticks)
    ticks = [(b - a) * 120 for a, b in zip(stamps, stamps[1:])]
    assert all(abs(t - round(t)) < 1e-3 for t in ticks), ticks
    c0 = _seconds(driver.clocks[-1].clock)
    assert wait_for(lambda: _seconds(driver.clocks[-1].clock) > c0 + 0.1, 5)
    # the driver's clock is near the wall clock (real_time_factor 1)
    assert abs(_seconds(driver.clocks[-1].clock) - time.time()) < 5.0


def test_an_arm_trajectory_is_followed(driver):
    from graspq_core.simulation.config import load_config
    initial = list(load_config().arm.initial_joints)
    q = [driver.position(n) for n in ARM]
    assert max(abs(a - b) for a, b in zip(q, initial)) < 1e-3
    goal = list(initial)
    goal[0] += 0.1
    order = ARM[::-1]   # any order
    driver.arm.publish(trajectory(order, ([goal[ARM.index(n)] for n in order], 1.0)))
    driver.wait_driver_time(0.5)
    middle = driver.position(ARM[0])
    assert initial[0] + 0.02 < middle < goal[0] - 0.02   # on its way
    driver.wait_driver_time(0.7)
    q = [driver.position(n) for n in ARM]
    assert max(abs(a - b) for a, b in zip(q, goal)) < 1e-3, (q, goal)


def test_bad_arm_trajectories_are_ignored(driver):
    before = [driver.position(n) for n in ARM]
    wrong = ['joint_x'] + ARM[1:]
    driver.arm.publish(trajectory(wrong, ([0.3] * 7, 1.0)))
    out_of_limits = [before[0] + 0.3] + before[1:]
    out_of_limits[3] = 2.5   # joint 4 is limited to +-2.094
    driver.arm.publish(trajectory(ARM, (out_of_limits, 1.0)))
    driver.arm.publish(trajectory(ARM, ([v + 0.05 for v in before], 1.0),
                                  ([v + 0.1 for v in before], 0.5)))  # times decrease
    driver.arm.publish(trajectory(ARM, (before[:6], 1.0)))  # a point too short
    driver.wait_driver_time(1.2)
    after = [driver.position(n) for n in ARM]
    assert max(abs(a - b) for a, b in zip(after, before)) < 1e-6
    assert wait_for(lambda: driver.proc.output().count('rejected:') >= 4, 5), \
        driver.proc.output()
    assert "unknown joint 'joint_x'" in driver.proc.output()


def test_hand_closes_and_place_object(driver):
    fingers = ['f1_med_joint', 'f2_med_joint', 'f3_med_joint']
    before = [driver.position(n) for n in fingers]
    driver.hand.publish(trajectory(fingers, ([2.4] * 3, 0.0, [3.0] * 3)))
    driver.wait_driver_time(1.0)
    closed = [driver.position(n) for n in fingers]
    assert all(c > b + 0.5 for b, c in zip(before, closed)), (before, closed)
    i = list(driver.last().name).index('f1_med_joint')
    assert driver.last().effort[i] != 0.0
    # forward command: every joint back open
    driver.forward.publish(Float64MultiArray(data=[0.0] * len(HAND)))
    driver.wait_driver_time(1.0)
    assert all(driver.position(n) < c - 0.3 for n, c in zip(fingers, closed))
    response = call(driver.client.node, Trigger, f'{NS}/sim_driver/place_object',
                    Trigger.Request(), 30)
    assert response.success, response.message
    assert 'stable pose 0' in response.message
    # another stable pose at run time; a pose that does not exist is refused
    assert driver.set_param('orientation_id', 1).successful
    response = call(driver.client.node, Trigger, f'{NS}/sim_driver/place_object',
                    Trigger.Request(), 30)
    assert response.success and 'stable pose 1' in response.message, response.message
    assert not driver.set_param('orientation_id', 100000).successful
    assert driver.set_param('orientation_id', 0).successful


def test_publish_joint_states_switch(driver):
    assert driver.set_param('publish_joint_states', False).successful
    # the driver's time once it has stopped: the last /clock heard 0.5 s after the switch (a
    # clock message heard at once may be older than the last joint states, on a loaded machine)
    time.sleep(0.5)
    off = _seconds(driver.clocks[-1].clock)
    count = len(driver.states)
    # the simulation goes on (its time runs slower than the wall's on a loaded machine)
    assert wait_for(lambda: _seconds(driver.clocks[-1].clock) > off + 0.3, 10)
    late = [m for m in driver.states[count:] if _seconds(m.header.stamp) > off]
    assert not late, [_seconds(m.header.stamp) - off for m in late]
    assert driver.set_param('publish_joint_states', True).successful
    assert wait_for(lambda: len(driver.states) > count + 5
                    and _seconds(driver.states[-1].header.stamp) > off + 0.3, 10)


def test_a_bad_parameter_exits_with_status_2(tmp_path, ros_env):
    p = Process([_exe(), '--ros-args', '-r', '__ns:=/sim_driver_bad', '-p',
                 'real_time_factor:=-1.0'], str(tmp_path / 'bad.log'), env=dict(os.environ))
    assert wait_for(lambda: p.proc.poll() is not None, 30), p.output()
    assert p.proc.returncode == 2, p.output()
    assert 'real_time_factor' in p.output()
    p.stop()


def test_graspq_up_starts_it_on_request_and_the_tracker_follows_its_truth(tmp_path, ros_env):
    from geometry_msgs.msg import PoseStamped
    from conftest import graspq_exe
    ns = '/sim_driver_up'
    argv = [graspq_exe(), 'up', '--namespace', ns, '--nodes', 'object_tracker',
            '--with', 'sim_driver', '--log-dir', str(tmp_path / 'logs')]
    argv += [a for t in ('joint_states', 'clock', 'arm_command', 'hand_command', 'hand_forward')
             for a in ('-p', f'sim_driver:{t}_topic:={ns}/{t}')]
    up = Process(argv, str(tmp_path / 'up.log'), env=dict(os.environ))
    client = Client('sim_driver_up_test', single_threaded=True)
    try:
        truth, tracked, states = [], [], []
        node = client.node
        node.create_subscription(PoseStamped, f'{ns}/sim/object_pose_true', truth.append, 10)
        node.create_subscription(PoseStamped, f'{ns}/object_pose', tracked.append, 10)
        node.create_subscription(JointState, f'{ns}/joint_states', states.append, 10)
        assert wait_for(lambda: truth and tracked and states, 60), up.output()
        t, e = truth[-1].pose.position, tracked[-1].pose.position
        assert truth[-1].header.frame_id == 'world'
        assert abs(t.x - e.x) < 0.05 and abs(t.z - e.z) < 0.05   # the noisy truth
    finally:
        client.close()
        code = up.stop(30)
    assert code == 0, up.output()


def test_in_process_hand_interpolation_subsets_and_arm_hold():
    """The driver's command semantics, ticked by hand (no timing): a hand trajectory over a
    subset interpolates from the current targets with its torque limits, a later command takes
    only its own joints, an empty arm trajectory stops the arm where it is."""
    import numpy as np
    from graspq_nodes.sim_driver import SimDriver
    context = rclpy.Context()
    context.init()
    node = SimDriver(context=context)
    try:
        node.stop_control_loop()   # ticked below
        dt = node.world.dt * node._k
        med = ['f1_med_joint', 'f2_med_joint', 'f3_med_joint']
        cols = [node.hand_names.index(n) for n in med]
        node._on_hand(trajectory(med, ([1.0] * 3, 1.0, [2.0] * 3), ([2.0] * 3, 2.0, [4.0] * 3)))
        for _ in range(int(round(0.5 / dt))):
            node._tick()
        assert np.allclose(node._hand_targets[cols], 0.5, atol=1e-6)
        assert np.allclose(node._hand_forces[cols], 2.0)
        # f1 taken by a command of its own; f2 and f3 go on
        node._on_hand(trajectory(['f1_med_joint'], ([0.2], 0.0)))
        assert node._hand_targets[cols[0]] == 0.2
        assert node._hand_forces[cols[0]] == node.world.mhand.hold_torque
        for _ in range(int(round(1.0 / dt))):
            node._tick()
        assert np.allclose(node._hand_targets[cols], [0.2, 1.5, 1.5], atol=1e-6)
        assert np.allclose(node._hand_forces[cols], [node.world.mhand.hold_torque, 4.0, 4.0])
        for _ in range(int(round(1.0 / dt))):
            node._tick()
        assert np.allclose(node._hand_targets[cols], [0.2, 2.0, 2.0]) and not node._hand_motions
        # a bad hand command changes nothing
        node._on_hand(trajectory(['f1_med_joint'], ([9.0], 0.0)))
        node._on_hand(trajectory(['f1_med_joint'], ([1.0], 0.0, [-1.0])))
        assert node._hand_targets[cols[0]] == 0.2
        # the arm: a move, stopped half way by an empty trajectory
        q0 = node._arm_q.copy()
        node._on_arm(trajectory(ARM, (q0 + 0.2, 1.0)))
        for _ in range(int(round(0.5 / dt))):
            node._tick()
        assert np.allclose(node._arm_q, q0 + 0.1, atol=1e-6)
        node._on_arm(JointTrajectory())
        for _ in range(10):
            node._tick()
        assert np.allclose(node.world.arm_positions(), q0 + 0.1, atol=1e-6)
    finally:
        node.close()
        node.destroy_node()
        context.try_shutdown()
