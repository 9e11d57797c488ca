"""The ros backend's settings and its hand adapter, without a running graph."""

import numpy as np
import pytest

from graspq_core.errors import InputError

pytest.importorskip('trajectory_msgs')
from graspq_nodes.ros_robot import COMMAND_LATENCY_PERIODS, RosRobotSettings
from graspq_nodes.ros_robot import _RemoteHand


@pytest.mark.parametrize('change, message', [
    ({'hand_command': 'torque'}, "'trajectory' or 'forward'"),
    ({'feedback_timeout': 0.0}, 'feedback_timeout must be in'),
    ({'motion_timeout': float('nan')}, 'motion_timeout must be in'),
    ({'velocity_scale': 1.5}, 'velocity_scale'),
    ({'hand_workspace_min': (0, 0, 1), 'hand_workspace_max': (1, 1, 0.5)}, 'min < max'),
    ({'arm_command_topic': ''}, 'arm_command_topic is empty'),
])
def test_bad_settings_are_refused_with_what_is_wrong(change, message):
    with pytest.raises(InputError, match=message):
        RosRobotSettings(**change).validate()


def test_the_closing_rule_allows_for_the_command_round_trip():
    from graspq_core.objects import load_object
    from graspq_core.simulation.world import World

    class Robot:
        shadow = World.create(load_object('bottle'), 'barrett', arm=False)

    try:
        model = Robot.shadow.mhand
        remote = _RemoteHand(Robot, 1 / 120)
        assert remote.names == model.names and np.array_equal(remote.upper, model.upper)
        # a joint closing at the datasheet speed moves this far while a command travels
        margin = remote.lag_tol - model.lag_tol
        assert margin >= COMMAND_LATENCY_PERIODS / 120 * model.speed * 0.999
    finally:
        Robot.shadow.close()


@pytest.fixture
def offline_robot():
    """A RosRobot on a node of its own context, with no robot on the graph: what it checks
    before it sends anything."""
    import rclpy
    from graspq_core.execution.arm import ArmKinematics
    from graspq_core.objects import load_object
    from graspq_core.simulation.world import World
    from graspq_nodes.ros_robot import RosRobot
    context = rclpy.Context()
    context.init()
    node = rclpy.create_node('offline_robot_test', context=context)
    world = World.create(load_object('bottle'), 'barrett')
    kin = ArmKinematics(world.urdf_path, world.cfg.arm)
    robot = RosRobot(node, world, kin, RosRobotSettings(hand_workspace_max=(1.5, 1.5, 0.9),
                                                        feedback_timeout=0.3))
    yield robot
    robot.close()
    kin.close()
    world.close()
    node.destroy_node()
    context.try_shutdown()


def test_motions_over_the_limits_are_refused_before_anything_is_sent(offline_robot):
    from graspq_core.execution.robot import RobotFault
    robot = offline_robot
    q0 = np.asarray(robot.cfg.arm.initial_joints, float)
    assert robot.kin.fk(q0)[2, 3] < 0.9
    robot._check_motion(q0, [q0 + 0.05], [1.0])                  # slow and inside: fine
    with pytest.raises(RobotFault, match='rad/s, over its limit') as fast:
        robot._check_motion(q0, [q0 + 0.5], [0.01])               # 50 rad/s
    with pytest.raises(RobotFault, match='workspace box') as high:
        up = q0.copy()
        up[3] += 0.8                                              # unfold the elbow: hand up
        assert robot.kin.fk(up)[2, 3] > 0.9
        robot._check_motion(q0, [up], [10.0])
    assert fast.value.reason == high.value.reason == 'motion_refused'


def test_no_joint_states_is_a_robot_timeout_that_says_what_is_missing(offline_robot):
    from graspq_core.execution.robot import RobotFault
    with pytest.raises(RobotFault, match='no joint states on /joint_states for 0.3 s') as lost:
        offline_robot.wait(0.1)
    assert lost.value.reason == 'robot_timeout'


def test_with_no_action_server_auto_takes_the_topics_and_action_refuses(offline_robot):
    from graspq_core.execution.robot import RobotFault
    robot = offline_robot
    assert robot.settings.trajectory_interface == 'auto'
    robot._choose_interface()
    assert robot._via_action == {'arm': False, 'hand': False}
    robot.settings.trajectory_interface = 'action'
    with pytest.raises(RobotFault, match='/arm_controller/follow_joint_trajectory is not '
                                         'available') as missing:
        robot._choose_interface()
    assert missing.value.reason == 'robot_timeout'


def test_each_end_of_a_trajectory_goal_has_its_reason():
    from control_msgs.action import FollowJointTrajectory

    from graspq_core.execution.protocol import REASONS
    from graspq_nodes.trajectory_action import fault_of, SentGoal
    result = FollowJointTrajectory.Result

    def ended(status, code=result.SUCCESSFUL, superseded=False):
        goal = SentGoal('the move')
        goal.status, goal.error_code, goal.superseded = status, code, superseded
        return fault_of(goal)

    assert ended('succeeded') is None and ended('accepted') is None
    assert ended('rejected')[0] == 'trajectory_rejected'
    assert ended('canceled')[0] == 'trajectory_cancelled'
    assert ended('aborted', result.GOAL_TOLERANCE_VIOLATED)[0] == 'goal_tolerance_violated'
    assert ended('aborted', result.PATH_TOLERANCE_VIOLATED)[0] == 'path_tolerance_violated'
    assert ended('aborted', result.INVALID_GOAL)[0] == 'trajectory_aborted'
    assert ended('aborted', superseded=True) is None   # our own newer goal replaced it
    for reason in ('trajectory_rejected', 'trajectory_cancelled', 'goal_tolerance_violated',
                   'path_tolerance_violated', 'trajectory_aborted'):
        assert REASONS[reason][0] == 'UNKNOWN'   # Not valid
