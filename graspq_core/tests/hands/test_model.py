"""Hand models: discovery, YAML + URDF consistency, pybullet loading and joint limits."""

import numpy as np
import pybullet as pb
import pytest

from graspq_core.errors import InputError, UnknownNameError
from graspq_core.hands import list_hands, load_hand
from graspq_core.hands.bullet import HandBody


@pytest.fixture
def client():
    c = pb.connect(pb.DIRECT)
    yield c
    pb.disconnect(c)


def test_builtin_hands_are_discovered():
    assert {'barrett', 'sdh', 'parallel_jaw'} <= set(list_hands())


def test_unknown_hand_is_a_one_line_error():
    with pytest.raises(UnknownNameError, match='unknown hand'):
        load_hand('no_such_hand')


@pytest.mark.parametrize('name, n_joints, n_preshapes', [
    ('barrett', 8, 4), ('sdh', 8, 4), ('parallel_jaw', 2, 1)])
def test_joint_counts_and_preshapes(name, n_joints, n_preshapes):
    hand = load_hand(name)
    assert len(hand.joint_names) == n_joints
    assert len(hand.preshapes) == n_preshapes
    assert hand.palm_offset > 0
    for shape in hand.preshapes:
        assert set(shape) == set(hand.joint_names)
        for joint, value in shape.items():
            lower, upper = hand.limits[joint]
            assert lower - 1e-9 <= value <= upper + 1e-9


def test_barrett_preshapes_are_the_thesis_spreads_mirrored():
    spreads = [(s['f1_spread'], s['f2_spread']) for s in load_hand('barrett').preshapes]
    assert np.allclose(spreads, [(a, a) for a in (0, np.pi / 4, np.pi / 2, 3 * np.pi / 4)],
                       atol=1e-5)


def test_link_chains_follow_the_urdf_tree():
    hand = load_hand('barrett')
    names = hand.joint_names
    chain = [names[i] for i in hand.link_chains['f1_dist']]
    assert chain == ['f1_spread', 'f1_med_joint', 'f1_dist_joint']
    assert [names[i] for i in hand.link_chains['f3_dist']] == ['f3_med_joint', 'f3_dist_joint']
    assert hand.link_chains['palm'] == ()


@pytest.mark.parametrize('name', ['barrett', 'sdh', 'parallel_jaw'])
def test_urdf_loads_and_pybullet_enforces_the_limits(name, client):
    hand = load_hand(name)
    hb = HandBody(hand, client)
    assert pb.getNumJoints(hb.body, physicsClientId=client) >= len(hand.joint_names)
    # drive every joint hard (twice its URDF effort) beyond its upper limit: the URDF limits
    # must hold. Not harder: the fingers collide with each other, and at 50 N m (25x the SDH's
    # torque) the crushed fingers pushed a distal 0.04 rad past its limit
    hb.reset(hand.preshapes[0])
    targets = hb.upper + 1.0
    effort = {j.name: j.effort for j in hand.movable_joints}
    forces = np.array([2.0 * max(effort[n], 1.0) for n in hb.names])
    for _ in range(240):
        hb.command(targets, forces)
        pb.stepSimulation(physicsClientId=client)
    q = hb.positions()
    assert np.all(q <= hb.upper + 0.02)
    assert np.all(q >= hb.lower - 0.02)


def test_joint_data_gives_world_axes_and_origins(client):
    hand = load_hand('barrett')
    hb = HandBody(hand, client)
    hb.place((0.1, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    hb.reset(hand.preshapes[0])
    joints, chains = hand.joint_data(hb.body, client, hb.index)
    assert [j.name for j in joints] == list(hand.joint_names)
    by_name = {j.name: j for j in joints}
    # the F3 flexion axis is the hand x axis, 0.05 m out along y at the knuckle height
    assert np.allclose(by_name['f3_med_joint'].axis, [1, 0, 0], atol=1e-6)
    assert np.allclose(by_name['f3_med_joint'].origin, [0.1, 0.05, 0.0754], atol=1e-6)
    assert np.allclose(np.linalg.norm([j.axis for j in joints], axis=1), 1.0)
    assert chains == hand.link_chains


def test_bad_yaml_is_rejected(tmp_path):
    (tmp_path / 'hand.yaml').write_text('name: x\nclosing: {rule: independent, joints: {}}\n')
    (tmp_path / 'hand.urdf').write_text('<robot name="x"><link name="a"/></robot>')
    with pytest.raises(InputError, match='palm_offset'):
        load_hand(str(tmp_path))


def test_a_new_hand_is_one_folder(tmp_path):
    import shutil

    from graspq_core.hands import HANDS_DIR
    folder = tmp_path / 'my_jaw'
    shutil.copytree(HANDS_DIR / 'parallel_jaw', folder)
    hand = load_hand(str(folder))
    assert hand.joint_names == ('left_finger_joint', 'right_finger_joint')


def test_self_collision_exclude_is_checked(tmp_path):
    import shutil

    from graspq_core.hands import HANDS_DIR
    barrett = load_hand('barrett')
    assert ['f3_med', 'f1_med'] in barrett.description['self_collision_exclude']
    text = (HANDS_DIR / 'barrett' / 'hand.yaml').read_text()
    for i, (pairs, message) in enumerate([
            ('f3_med', 'must be a list of \\[link, link\\] name pairs'),
            ('[[f3_med, f1_med, f2_med]]', 'must be a list of \\[link, link\\] name pairs'),
            ('[[f3_med, 3]]', 'must be a list of \\[link, link\\] name pairs'),
            ('[[f3_med, no_such_link]]', "unknown links \\['no_such_link'\\]")]):
        folder = tmp_path / f'hand{i}'
        shutil.copytree(HANDS_DIR / 'barrett', folder)
        start = text.index('self_collision_exclude:')
        end = text.index('mimic:')
        (folder / 'hand.yaml').write_text(text[:start] + f'self_collision_exclude: {pairs}\n'
                                          + text[end:])
        with pytest.raises(InputError, match=message):
            load_hand(str(folder))
    folder = tmp_path / 'empty'
    shutil.copytree(HANDS_DIR / 'barrett', folder)
    start, end = text.index('self_collision_exclude:'), text.index('mimic:')
    (folder / 'hand.yaml').write_text(text[:start] + 'self_collision_exclude: []\n' + text[end:])
    assert load_hand(str(folder)).description['self_collision_exclude'] == []
