"""Contact regions: a touching link's whole patch on the object, not Bullet's one manifold point."""

import numpy as np
import pytest
import trimesh

from scipy.spatial.transform import Rotation

from graspq_core.candidates import Candidate
from graspq_core.closure import close_candidate, closure_world
from graspq_core.closure.regions import (add_regions, box_points, cylinder_points, part_planes,
                                         parts_distance)
from graspq_core.hands import load_hand
from graspq_core.objects import make_object
from graspq_core.objects.cache import obj_text
from graspq_core.execution.handmade import upright_orientation
from graspq_core.types import Contact, Pose


@pytest.fixture(scope='module')
def can():
    """A 6 x 10 cm can of 0.2 kg, standing."""
    return make_object(trimesh.creation.cylinder(radius=0.03, height=0.1, sections=32),
                       mass=0.2, id='can')


def side(obj, hand, standoff=0.0):
    """Approaching the can's axis horizontally along world -x, at half its height."""
    o = upright_orientation(obj)
    with closure_world(obj, hand) as world:
        rest = world.resting_pose(o)
    lo, hi = obj.bounds
    centre = rest[:3, :3] @ np.r_[obj.center[:2], (lo[2] + hi[2]) / 2] + rest[:3, 3]
    pose = np.eye(4)
    pose[:3, :3] = Rotation.from_euler('y', -90, degrees=True).as_matrix()
    pose[:3, 3] = centre + [0.25, 0.0, 0.0]
    cand = Candidate('side', obj.id, hand.name,
                     Pose.from_matrix(np.linalg.inv(rest) @ pose, 'object'),
                     dict(hand.preshapes[0]), 0, approach={'standoff': standoff})
    return cand, o


@pytest.fixture
def slab_planes(tmp_path):
    """A 10 x 10 x 2 cm slab centred at the origin (top face z = 0.01), as one convex part."""
    path = tmp_path / 'slab.obj'
    path.write_text(obj_text([trimesh.creation.box(extents=(0.1, 0.1, 0.02))]))
    return part_planes(path)


def test_primitive_samples_lie_on_their_surfaces():
    p = box_points((0.04, 0.02, 0.01), 0.002)
    half = np.array([0.02, 0.01, 0.005])
    assert np.all(np.abs(p) <= half + 1e-12)
    assert np.all(np.isclose(np.abs(p), half).any(axis=1))
    c = cylinder_points(0.01, 0.03, 0.002)
    on_mantle = np.isclose(np.hypot(c[:, 0], c[:, 1]), 0.01)
    on_ends = np.isclose(np.abs(c[:, 2]), 0.015)
    assert np.all(on_mantle | on_ends)


def test_distance_to_convex_parts(slab_planes):
    d, n = parts_distance(np.array([[0.0, 0.0, 0.013], [0.01, 0.0, 0.0], [0.0, 0.06, 0.0]]),
                          slab_planes)
    assert d == pytest.approx([0.003, -0.01, 0.01])
    assert n[0] == pytest.approx([0, 0, 1])
    assert n[2] == pytest.approx([0, 1, 0])


def _pad(tilt=0.0):
    """A 4 x 2 cm pad (its face z = 0 in its frame), tilted about its y axis."""
    p = box_points((0.04, 0.02, 0.004), 0.002)
    p = p[np.isclose(p[:, 2], -0.002)]            # the face that touches
    p[:, 2] = 0.0
    c, s = np.cos(tilt), np.sin(tilt)
    return p @ np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]).T


def test_a_flat_pad_on_a_face_reads_its_whole_patch(slab_planes):
    frame = np.eye(4)
    frame[2, 3] = 0.01                             # the pad lies on the top face
    bullet = Contact(point=np.array([0.019, 0.009, 0.01]), normal=np.array([0.0, 0.0, -1.0]),
                     link='pad', joints=(), force=5.0)
    out = add_regions([bullet], {'pad': frame}, {'pad': _pad()}, slab_planes, 5e-4, 0.003)
    assert out[0] is bullet                        # Bullet's point stays as it was read
    points = np.array([c.point for c in out])
    assert len(out) > 20                           # 4 x 2 cm at 3 mm: the patch, not a point
    assert np.ptp(points[:, 0]) > 0.03 and np.ptp(points[:, 1]) > 0.012
    assert np.allclose(points[:, 2], 0.01)
    assert all(np.allclose(c.normal, [0, 0, -1]) for c in out)
    assert sum(c.force for c in out) == pytest.approx(5.0)


def test_a_pad_touching_by_its_edge_reads_a_line(slab_planes):
    frame = np.eye(4)
    frame[:3, 3] = [0.0, 0.0, 0.01]
    pad = _pad(tilt=0.3)                           # its x = +0.02 edge is the lowest
    pad[:, 2] -= pad[:, 2].min()
    bullet = Contact(point=np.array([pad[np.argmin(pad[:, 2]), 0], 0.0, 0.01]),
                     normal=np.array([0.0, 0.0, -1.0]), link='pad', joints=(), force=1.0)
    out = add_regions([bullet], {'pad': frame}, {'pad': pad}, slab_planes, 5e-4, 0.003)
    points = np.array([c.point for c in out])
    assert np.ptp(points[:, 0]) < 0.003            # one line across the pad's width ...
    assert np.ptp(points[:, 1]) > 0.012            # ... along the edge


def test_regions_only_add_contacts_to_a_closure(can):
    hand = load_hand('barrett')
    cand, o = side(can, hand, standoff=0.0)
    plain = close_candidate(can, hand, cand, o)                  # the default: Bullet's points
    full = close_candidate(can, hand, cand, o, config={'closure': {'contact_regions': True}})
    assert plain.status == full.status == 'ok'
    before = {(c.link, tuple(np.round(c.point, 9))) for c in plain.grasp.contacts}
    after = {(c.link, tuple(np.round(c.point, 9))) for c in full.grasp.contacts}
    assert before <= after and len(after) > len(before)
    assert {c.link for c in plain.grasp.contacts} == {c.link for c in full.grasp.contacts}
    # a wrench set that only grows keeps force closure
    assert full.metrics.force_closure or not plain.metrics.force_closure
    assert full.metrics.values[6] >= plain.metrics.values[6] - 1e-12
