"""The ros backend's settings and its hand adapter, without a running graph."""

import numpy as np
import pytest

from graspq_core.errors import InputError

pytest.importorskip('trajectory_msgs')
from graspq_nodes.ros_robot import COMMAND_LATENCY_PERIODS, RosRobotSettings  # noqa: E402
from graspq_nodes.ros_robot import _RemoteHand  # noqa: E402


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
