import math

import numpy as np
import pytest

from graspq_core.errors import InputError
from graspq_core.types import Pose

pytest.importorskip('geometry_msgs')
from graspq_nodes.conversions import pose_from_msg, pose_to_msg


def test_pose_round_trip_keeps_frame_and_values():
    pose = Pose(np.array([0.1, -0.2, 0.3]), np.array([0.0, 0.0, math.sin(0.2), math.cos(0.2)]),
                'base_link')
    back = pose_from_msg(pose_to_msg(pose))
    assert back.frame_id == 'base_link'
    assert np.allclose(back.position, pose.position)
    assert np.allclose(back.quaternion, pose.quaternion)


@pytest.mark.parametrize('field, value, message', [
    ('x', float('nan'), 'NaN'),
    ('w', 2.0, 'not normalised'),
])
def test_bad_poses_are_rejected(field, value, message):
    msg = pose_to_msg(Pose.identity('world'))
    if field == 'x':
        msg.pose.position.x = value
    else:
        msg.pose.orientation.w = value
    with pytest.raises(InputError, match=message):
        pose_from_msg(msg)
    msg = pose_to_msg(Pose.identity(''))
    with pytest.raises(InputError, match='frame_id'):
        pose_from_msg(msg)
