"""Static closure in pybullet: contacts on the expected links, normals into the object, statuses."""

import numpy as np
import pybullet as pb
import pytest
import trimesh
from scipy.spatial.transform import Rotation

from graspq_core.candidates import Candidate
from graspq_core.closure import ClosureSettings, close_candidate, get_scene
from graspq_core.hands import load_hand
from graspq_core.objects import make_object
from graspq_core.types import Pose

FROM_ABOVE = Rotation.from_euler('x', 180, degrees=True)      # hand +z = world -z
FROM_SIDE = Rotation.from_euler('y', -90, degrees=True)       # hand +z = world -x


def candidate(hand, position, rotation, preshape_index=0, standoff=0.01):
    return Candidate(id='test', object_id='test', hand=hand.name,
                     pose=Pose(np.asarray(position, float), rotation.as_quat(), 'object'),
                     preshape=hand.preshapes[preshape_index], preshape_index=preshape_index,
                     approach={'standoff': standoff})


@pytest.fixture(scope='module')
def sphere():
    return make_object(trimesh.creation.icosphere(subdivisions=2, radius=0.035), mass=0.1,
                       id='sphere')


@pytest.fixture(scope='module')
def cylinder():
    return make_object(trimesh.creation.cylinder(radius=0.03, height=0.2, sections=24), mass=0.2,
                       id='cylinder')


def finger_of(hand, link):
    return next((name for name, links in hand.fingers.items() if link in links), None)


def assert_normals_into(contacts, center, axis=None):
    for c in contacts:
        inward = np.asarray(center, float) - c.point
        if axis is not None:  # cylinder: radial part only, caps excluded
            if abs(c.normal @ axis) > 0.5:
                continue
            inward = inward - (inward @ axis) * axis
        assert c.normal @ inward > 0, (c.link, c.point, c.normal)
        assert np.linalg.norm(c.normal) == pytest.approx(1.0)


@pytest.mark.parametrize('preshape_index', [0, 2])
def test_barrett_on_a_sphere_touches_with_all_three_fingers(sphere, preshape_index):
    hand = load_hand('barrett')
    r = close_candidate(sphere, hand, candidate(hand, sphere.center + [0, 0, 0.2], FROM_ABOVE,
                                                preshape_index))
    assert r.status == 'ok'
    fingers = {finger_of(hand, c.link) for c in r.grasp.contacts}
    assert fingers == {'f1', 'f2', 'f3'}
    assert_normals_into(r.grasp.contacts, sphere.center)
    for c in r.grasp.contacts:
        assert c.joints == hand.link_chains[c.link]
    assert not r.info['unstable']


def test_barrett_on_a_cylinder_wraps_it(cylinder):
    hand = load_hand('barrett')
    r = close_candidate(cylinder, hand, candidate(hand, cylinder.center + [0.2, 0, 0], FROM_SIDE))
    assert r.status == 'ok'
    assert {finger_of(hand, c.link) for c in r.grasp.contacts} == {'f1', 'f2', 'f3'}
    assert_normals_into(r.grasp.contacts, cylinder.center, axis=np.array([0.0, 0.0, 1.0]))


def test_sdh_on_a_sphere_and_a_cylinder(sphere, cylinder):
    hand = load_hand('sdh')
    r = close_candidate(sphere, hand, candidate(hand, sphere.center + [0, 0, 0.25], FROM_ABOVE))
    assert r.status == 'ok'
    assert {finger_of(hand, c.link) for c in r.grasp.contacts} == {'f1', 'f2', 'thumb'}
    assert_normals_into(r.grasp.contacts, sphere.center)
    rot = FROM_SIDE * Rotation.from_euler('z', 90, degrees=True)
    r = close_candidate(cylinder, hand, candidate(hand, cylinder.center + [0.25, 0, 0], rot))
    assert r.status == 'ok'
    assert {finger_of(hand, c.link) for c in r.grasp.contacts} == {'f1', 'f2', 'thumb'}
    assert_normals_into(r.grasp.contacts, cylinder.center, axis=np.array([0.0, 0.0, 1.0]))


def test_parallel_jaw_pinches_a_cylinder_from_both_sides(cylinder):
    hand = load_hand('parallel_jaw')
    rot = FROM_SIDE * Rotation.from_euler('z', 90, degrees=True)
    r = close_candidate(cylinder, hand, candidate(hand, cylinder.center + [0.2, 0, 0], rot))
    assert r.status == 'ok'
    assert {c.link for c in r.grasp.contacts} == {'left_finger', 'right_finger'}
    assert_normals_into(r.grasp.contacts, cylinder.center, axis=np.array([0.0, 0.0, 1.0]))
    q = dict(zip(r.grasp.joint_names, r.grasp.joint_positions))
    # both jaws stop on the 6 cm cylinder: 0.0425 - 0.03 = 0.0125 m of travel each
    assert q['left_finger_joint'] == pytest.approx(0.0125, abs=0.002)
    assert q['right_finger_joint'] == pytest.approx(0.0125, abs=0.002)


def test_grasp_carries_joint_data_and_metrics(sphere):
    hand = load_hand('barrett')
    r = close_candidate(sphere, hand, candidate(hand, sphere.center + [0, 0, 0.2], FROM_ABOVE))
    assert [j.name for j in r.grasp.joints] == list(hand.joint_names)
    assert r.grasp.hand_pose.frame_id == 'object'
    # the contact approach moved the hand down the ray to the sphere, then back by the standoff
    assert r.grasp.hand_pose.position[2] < 0.2
    assert r.metrics is not None
    assert set(r.metrics.raw) >= {'QA1', 'QB1', 'QD1'}
    assert np.isfinite(r.metrics.raw['QB1'])


@pytest.fixture(scope='module')
def pose_client():
    client = pb.connect(pb.DIRECT)
    get_scene(client, ClosureSettings(approach='pose'))
    yield client
    pb.disconnect(client)


def test_start_in_collision_is_detected(sphere, pose_client):
    hand = load_hand('barrett')
    # palm surface 1 cm inside the sphere
    pose = sphere.center + [0, 0, 0.035 - 0.01 + hand.palm_offset]
    r = close_candidate(sphere, hand, candidate(hand, pose, FROM_ABOVE), client=pose_client)
    assert r.status == 'in_collision'
    assert r.grasp is None and r.metrics is None


def test_closing_far_from_the_object_touches_nothing(sphere, pose_client):
    hand = load_hand('parallel_jaw')
    r = close_candidate(sphere, hand, candidate(hand, sphere.center + [0, 0, 0.5], FROM_ABOVE),
                        client=pose_client)
    assert r.status == 'no_contact'
    assert r.grasp.contacts == [] and r.metrics is None
    assert np.allclose(r.grasp.joint_positions, 0.0425, atol=0.002)


def test_contact_approach_reports_a_hand_trapped_inside():
    hand = load_hand('parallel_jaw')
    big = make_object(trimesh.creation.box(extents=(0.7, 0.7, 0.7)), mass=1.0, id='big')
    # the whole retreat segment (ClosureSettings.retreat, 0.25 m) lies inside the box
    r = close_candidate(big, hand, candidate(hand, big.center, FROM_ABOVE))
    assert r.status == 'in_collision'


def test_closure_is_deterministic(sphere):
    hand = load_hand('sdh')
    cand = candidate(hand, sphere.center + [0.003, 0, 0.25], FROM_ABOVE, 1)
    a = close_candidate(sphere, hand, cand)
    close_candidate(sphere, load_hand('barrett'), candidate(load_hand('barrett'),
                    sphere.center + [0, 0, 0.2], FROM_ABOVE))
    b = close_candidate(sphere, hand, cand)
    # the world is restored before every closing; what remains is Bullet's contact-solving order,
    # which follows the history of its pair cache and moves pushed joints by a few mrad
    assert np.allclose(a.grasp.joint_positions, b.grasp.joint_positions, atol=0.01)
    assert np.allclose(a.grasp.hand_pose.position, b.grasp.hand_pose.position)
    assert len(a.grasp.contacts) == len(b.grasp.contacts)
