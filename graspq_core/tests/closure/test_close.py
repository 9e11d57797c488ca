"""The one closing model: hands closing on objects resting on the table, free to move."""

import numpy as np
import pybullet as pb
import pytest
import trimesh
from scipy.spatial.transform import Rotation

from graspq_core.candidates import Candidate
from graspq_core.closure import close_candidate, closure_world
from graspq_core.execution.handmade import top_down_candidate, upright_orientation
from graspq_core.hands import load_hand
from graspq_core.objects import make_object
from graspq_core.types import Pose

POSE_APPROACH = {'closure': {'approach': 'pose'}}


@pytest.fixture(scope='module')
def can():
    """A 6 x 10 cm can of 0.2 kg, standing."""
    return make_object(trimesh.creation.cylinder(radius=0.03, height=0.1, sections=32),
                       mass=0.2, id='can')


@pytest.fixture(scope='module')
def cube():
    return make_object(trimesh.creation.box(extents=(0.06, 0.06, 0.06)), mass=0.15, id='cube')


def top(obj, hand, standoff=0.01, roll=0.0, preshape_index=0):
    o = upright_orientation(obj)
    with closure_world(obj, hand) as world:
        cand = top_down_candidate(world, o, standoff=standoff, roll=roll,
                                  preshape_index=preshape_index, candidate_id='top')
    cand.approach = {'standoff': standoff}
    return cand, o


def side(obj, hand, height=0.5, standoff=0.01, roll=0.0):
    """Approaching the object's axis horizontally along world -x, at ``height`` of its height."""
    o = upright_orientation(obj)
    with closure_world(obj, hand) as world:
        rest = world.resting_pose(o)
    lo, hi = obj.bounds
    centre = rest[:3, :3] @ np.r_[obj.center[:2], lo[2] + height * (hi[2] - lo[2])] + rest[:3, 3]
    rotation = Rotation.from_euler('y', -90, degrees=True) * Rotation.from_euler('z', roll)
    pose = np.eye(4)
    pose[:3, :3] = rotation.as_matrix()
    pose[:3, 3] = centre + [0.25, 0.0, 0.0]
    in_object = np.linalg.inv(rest) @ pose
    cand = Candidate('side', obj.id, hand.name, Pose.from_matrix(in_object, 'object'),
                     dict(hand.preshapes[0]), 0, approach={'standoff': standoff})
    return cand, o


def finger_of(hand, link):
    return next((name for name, links in hand.fingers.items() if link in links), hand.root_link)


def assert_normals_into_the_axis(contacts, obj):
    for c in contacts:
        inward = np.r_[obj.center[:2] - c.point[:2], 0.0]
        if np.linalg.norm(inward) < 1e-3 or abs(c.normal[2]) > 0.5:
            continue   # on a cap
        assert c.normal @ inward > 0, (c.link, c.point, c.normal)
        assert np.linalg.norm(c.normal) == pytest.approx(1.0)


@pytest.mark.parametrize('preshape_index', [0, 1])  # spread 0 and pi/4: F3 opposes F1, F2
def test_barrett_from_above_touches_with_all_three_fingers(can, preshape_index):
    hand = load_hand('barrett')
    cand, o = top(can, hand, preshape_index=preshape_index)
    r = close_candidate(can, hand, cand, o)
    assert r.status == 'ok'
    assert {finger_of(hand, c.link) for c in r.grasp.contacts} >= {'f1', 'f2', 'f3'}
    assert_normals_into_the_axis(r.grasp.contacts, can)
    for c in r.grasp.contacts:
        assert c.joints == hand.link_chains[c.link]
    assert not r.info['unstable'] and r.info['orientation_id'] == o


def test_barrett_from_the_side_wraps_the_can_and_reads_the_palm(can):
    hand = load_hand('barrett')
    cand, o = side(can, hand, standoff=0.0)
    r = close_candidate(can, hand, cand, o)
    assert r.status == 'ok'
    fingers = {finger_of(hand, c.link) for c in r.grasp.contacts}
    # the free can is pulled against the palm: a palm contact, read although the hand is a
    # fixed base in other scenes (two static bodies never make a contact in Bullet)
    assert {'f1', 'f2', 'f3'} <= fingers and hand.root_link in fingers
    assert_normals_into_the_axis(r.grasp.contacts, can)
    assert r.metrics is not None and r.metrics.force_closure


def test_sdh_from_above_on_a_bottle_and_a_box():
    # taller than the 10 cm can: the SDH's opened fingers (15.5 cm) sweep down to the table
    hand = load_hand('sdh')
    bottle = make_object(trimesh.creation.cylinder(radius=0.035, height=0.2, sections=32),
                         mass=0.3, id='tall_can')
    box = make_object(trimesh.creation.box(extents=(0.06, 0.05, 0.16)), mass=0.15, id='box')
    for obj in (bottle, box):
        cand, o = top(obj, hand)
        r = close_candidate(obj, hand, cand, o)
        assert r.status == 'ok', obj.id
        assert {finger_of(hand, c.link) for c in r.grasp.contacts} >= {'f1', 'f2', 'thumb'}


def test_parallel_jaw_pinches_the_can_from_both_sides(can):
    hand = load_hand('parallel_jaw')
    cand, o = top(can, hand, standoff=0.01)  # the 55 mm pads reach 4.5 cm down its sides
    r = close_candidate(can, hand, cand, o)
    assert r.status == 'ok'
    assert {c.link for c in r.grasp.contacts} == {'left_finger', 'right_finger'}
    q = dict(zip(r.grasp.joint_names, r.grasp.joint_positions))
    # the free can is pushed to the middle; both jaws stop on it: 0.0425 - 0.03 m of travel each
    assert q['left_finger_joint'] + q['right_finger_joint'] == pytest.approx(0.025, abs=0.003)


def test_grasp_carries_joint_data_metrics_and_the_pose_closed_from(can):
    hand = load_hand('barrett')
    cand, o = top(can, hand)
    far = Candidate(cand.id, cand.object_id, cand.hand,
                    Pose(cand.pose.position + cand.pose.matrix()[:3, 2] * -0.1,
                         cand.pose.quaternion, 'object'), cand.preshape, 0, cand.approach)
    r = close_candidate(can, hand, far, o)
    assert [j.name for j in r.grasp.joints] == list(hand.joint_names)
    assert r.grasp.hand_pose.frame_id == 'object'
    # the contact approach moved the hand down its axis to the can, then back by the standoff:
    # it closes from where the nearer candidate starts
    assert np.allclose(r.grasp.hand_pose.position, cand.pose.position, atol=0.002)
    assert r.metrics is not None and np.isfinite(r.metrics.raw['QB1'])


def test_starting_in_the_object_or_the_table_is_in_collision(can):
    hand = load_hand('barrett')
    cand, o = top(can, hand, standoff=-0.01 - 0.1)   # palm 11 cm down: inside the can
    r = close_candidate(can, hand, cand, o, config=POSE_APPROACH)
    assert (r.status, r.info['with']) == ('in_collision', 'object')
    assert r.grasp is None and r.metrics is None
    cand, o = side(can, hand, height=-0.2)  # its axis 2 cm under the table top
    cand.pose.position = cand.pose.position - 0.2 * cand.pose.matrix()[:3, 2]
    r = close_candidate(can, hand, cand, o, config=POSE_APPROACH)
    assert (r.status, r.info['with']) == ('in_collision', 'table')


def test_closing_far_from_the_object_touches_nothing(can):
    hand = load_hand('parallel_jaw')
    cand, o = top(can, hand, standoff=0.3)
    r = close_candidate(can, hand, cand, o, config=POSE_APPROACH)
    assert r.status == 'no_contact'
    assert r.grasp.contacts == [] and r.metrics is None
    assert np.allclose(r.grasp.joint_positions, 0.0425, atol=0.002)


def test_a_hand_trapped_inside_is_in_collision():
    hand = load_hand('parallel_jaw')
    big = make_object(trimesh.creation.box(extents=(0.7, 0.7, 0.7)), mass=1.0, id='big')
    # the whole retreat segment (closure.retreat, 0.25 m) lies inside the box
    cand = Candidate('in', 'big', hand.name, Pose(big.center, np.array([1.0, 0, 0, 0]), 'object'),
                     dict(hand.preshapes[0]), 0, approach={'standoff': 0.0})
    assert close_candidate(big, hand, cand, 0).status == 'in_collision'


def test_closure_does_not_depend_on_what_closed_before(can, cube):
    hand = load_hand('barrett')
    cand, o = top(can, hand)
    a = close_candidate(can, hand, cand, o)
    close_candidate(can, hand, side(can, hand)[0], o)
    close_candidate(cube, load_hand('sdh'), top(cube, load_hand('sdh'))[0], 0)
    close_candidate(cube, hand, top(cube, hand)[0], 0)
    b = close_candidate(can, hand, cand, o)
    assert a.status == b.status == 'ok'
    assert np.array_equal(a.grasp.joint_positions, b.grasp.joint_positions)
    assert np.array_equal(a.metrics.values, b.metrics.values, equal_nan=True)


def test_fingers_that_reach_the_table_stall_on_it():
    # from above a 5.6 cm lemon the Barrett's fingers wrap below its equator, down to the table
    from graspq_core.objects import load_object
    lemon = load_object('lemon')
    hand = load_hand('barrett')
    cand, o = top(lemon, hand, standoff=0.01)
    with closure_world(lemon, hand) as world:
        r = close_candidate(lemon, hand, cand, o, world=world)
        touching = pb.getContactPoints(world.hand_body, world.table,
                                       physicsClientId=world.client)
    assert touching and min(c[8] for c in touching) > -0.005   # on the table, not through it
    assert r.status in ('ok', 'no_contact')
