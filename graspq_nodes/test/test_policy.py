"""The file policy and the edge checks of the nodes, without a running graph."""

import math
import os

import pytest

from graspq_core.errors import InputError

pytest.importorskip('geometry_msgs')
from graspq_nodes.guard import one_line
from graspq_nodes.policy import _brief, FilePolicy
from graspq_nodes.validation import Workspace

BARRETT = os.path.join(os.path.dirname(__import__('graspq_core').__file__), 'hands', 'barrett')


@pytest.fixture
def dirs(tmp_path):
    inside, outside = tmp_path / 'data', tmp_path / 'elsewhere'
    for d in (inside / 'myhand', outside / 'hand', inside / 'model'):
        d.mkdir(parents=True)
    for d in (inside / 'myhand', outside / 'hand'):
        (d / 'hand.yaml').write_text('name: x\n')
    (inside / 'mesh.obj').write_text('v 0 0 0\n')
    (outside / 'mesh.obj').write_text('v 0 0 0\n')
    os.symlink(outside / 'hand', inside / 'escape')
    return inside, outside


def test_builtins_always_and_data_folders_only(dirs):
    inside, outside = dirs
    policy = FilePolicy([str(inside)])
    assert policy.hand('barrett') == 'barrett' and policy.object('bottle') == 'bottle'
    assert policy.hand('myhand') == str(inside / 'myhand')            # relative: in a data folder
    assert policy.hand(str(inside / 'myhand')) == str(inside / 'myhand')
    assert policy.object('mesh.obj') == str(inside / 'mesh.obj')
    assert policy.model('model') == str(inside / 'model') and policy.model('') == ''
    for name in (str(outside / 'hand'), 'escape', '../elsewhere/hand', '/etc', BARRETT):
        with pytest.raises(InputError, match='unknown hand'):
            policy.hand(name)
    with pytest.raises(InputError, match='unknown object'):
        policy.object(str(outside / 'mesh.obj'))
    with pytest.raises(InputError, match='refused'):
        policy.model(str(outside))


def test_a_refusal_says_nothing_about_what_exists(dirs):
    inside, outside = dirs
    policy = FilePolicy([str(inside)])

    def message(kind, name):
        with pytest.raises(InputError) as info:
            getattr(policy, kind)(name)
        return str(info.value).replace(_brief(name), '<name>')

    for kind, existing in (('hand', str(outside / 'hand')), ('object', str(outside / 'mesh.obj')),
                           ('model', str(outside))):
        assert message(kind, existing) == message(kind, str(outside / 'no_such_thing.obj'))


def test_no_data_folders_means_built_ins_only(dirs):
    inside, _ = dirs
    policy = FilePolicy([])
    with pytest.raises(InputError, match='none are configured'):
        policy.hand(str(inside / 'myhand'))
    with pytest.raises(InputError, match='data_dirs'):
        FilePolicy([str(inside / 'no_such_folder')])


@pytest.mark.parametrize('name, message', [('x' * 300, 'longer than'), ('a\x01b', 'control')])
def test_names_are_short_printable_strings(name, message):
    with pytest.raises(InputError, match=message):
        FilePolicy([]).hand(name)


def test_workspace_frames_and_bounds():
    from graspq_core.types import Pose
    from graspq_nodes.conversions import pose_to_msg
    import numpy as np
    ws = Workspace('world', (-1, -1, -1), (1, 1, 1))
    msg = pose_to_msg(Pose(np.array([0.5, 0, 0]), np.array([0, 0, 0, 1.0]), 'world'))
    assert ws.object_pose(msg).frame_id == 'world'
    msg.pose.position.x = 1e308
    with pytest.raises(InputError, match='outside the workspace'):
        ws.object_pose(msg)
    msg.pose.position.x = math.nan
    with pytest.raises(InputError, match='NaN'):
        ws.object_pose(msg)
    msg.pose.position.x, msg.header.frame_id = 0.0, 'nonsense'
    with pytest.raises(InputError, match="unknown frame 'nonsense'"):
        ws.object_pose(msg)
    with pytest.raises(InputError):
        Workspace('world', (1, 1, 1), (0, 0, 0))


def test_internal_errors_are_one_line_without_paths():
    text = one_line(FileNotFoundError(2, 'No such file', '/home/someone/secret/x.yaml'))
    assert '/home' not in text and 'internal error (FileNotFoundError' in text
    assert one_line(ValueError('a\nb')).count('\n') == 0
    long = one_line(InputError('x' * 1000))
    assert long.endswith('...') and len(long) == 300
