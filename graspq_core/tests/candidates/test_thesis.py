"""Candidate generation. The hand is a stand-in with the three attributes the generator reads
(``name``, ``preshapes``, ``palm_offset``): these tests check geometry, not a hand model."""

from types import SimpleNamespace

import numpy as np
import pytest
import trimesh

from graspq_core import geometry
from graspq_core.candidates import (CandidateParams, box_rays, cast_rays, generate_candidates,
                                    grid_offsets)
from graspq_core.errors import InputError
from graspq_core.objects import load_object, make_object


def Thesis(**fields):
    """The thesis sampler's settings."""
    return CandidateParams(sampler='thesis', **fields)


HAND = SimpleNamespace(name='stand_in', palm_offset=0.04,
                       preshapes=[{'spread': 0.0}, {'spread': np.pi / 4}])


@pytest.fixture(scope='module')
def cube():
    mesh = trimesh.creation.box(extents=(0.1, 0.1, 0.1))
    return make_object(mesh, mass=0.5, id='cube')


def test_grid_offsets_leave_out_edges():
    # Half side 5 cm: offsets -4..4 cm at 1 cm (the +-5 cm edges are left out); 0,+-2,+-4 at 2 cm.
    assert len(grid_offsets(0.05, 0.01)) == 9
    assert np.allclose(grid_offsets(0.05, 0.02), [-0.04, -0.02, 0.0, 0.02, 0.04])
    assert len(grid_offsets(0.003, 0.01)) == 1


@pytest.mark.parametrize('delta, per_face', [(0.01, 81), (0.02, 25), (0.03, 9)])
def test_number_of_rays_follows_delta(cube, delta, per_face):
    origins, directions = box_rays(cube.bounds, delta)
    assert len(origins) == 6 * per_face
    index, points, normals = cast_rays(cube.mesh, origins, directions)
    assert len(index) == len(origins)  # a box fills its bounding box: every ray hits
    assert np.allclose(normals, -directions[index])
    assert np.allclose(np.abs(points).max(axis=1), 0.05)


def test_first_hit_is_nearest_surface():
    # A ray through a hollow-free compound of two stacked boxes must stop at the top one.
    low = trimesh.creation.box(extents=(0.1, 0.1, 0.05))
    high = low.copy()
    high.apply_translation([0, 0, 0.06])
    mesh = trimesh.util.concatenate([low, high])
    index, points, _ = cast_rays(mesh, np.array([[0.0, 0.0, 1.0]]), np.array([[0.0, 0.0, -1.0]]))
    assert index.tolist() == [0]
    assert points[0, 2] == pytest.approx(0.085)


def test_full_product_count_without_cap(cube):
    params = Thesis(alpha_max=0.0, max_candidates=None)
    cands = generate_candidates(cube, HAND, params, seed=0)
    assert len(cands) == 486 * 1 * 2 * 5 * 2
    assert len({c.id for c in cands}) == len(cands)
    assert all(c.approach['alpha'] == 0.0 for c in cands)


def test_same_seed_same_candidates_and_different_seed_differs():
    obj = load_object('bottle')
    a = generate_candidates(obj, HAND, Thesis(), seed=3)
    b = generate_candidates(obj, HAND, Thesis(), seed=3)
    c = generate_candidates(obj, HAND, Thesis(), seed=4)
    assert len(a) == len(b) == 1000
    assert [x.id for x in a] == [x.id for x in b]
    assert np.allclose([x.pose.position for x in a], [x.pose.position for x in b])
    assert np.allclose([x.pose.quaternion for x in a], [x.pose.quaternion for x in b])
    suffixes = lambda cands: {x.id.split('-')[1] for x in cands}  # noqa: E731
    assert suffixes(a) != suffixes(c)
    # The light and heavy bottle share one mesh and one candidate set.
    heavy = generate_candidates(load_object('bottle', 'heavy'), HAND, Thesis(), seed=3)
    assert [x.id for x in heavy] == [x.id for x in a]


@pytest.mark.parametrize('method', ['rays', 'random'])
def test_candidate_geometry(method):
    obj = load_object('duck')
    params = Thesis(method=method, max_candidates=300)
    cands = generate_candidates(obj, HAND, params, seed=1)
    assert len(cands) == 300
    point = np.array([c.approach['surface_point'] for c in cands])
    normal = np.array([c.approach['surface_normal'] for c in cands])
    direction = np.array([c.approach['direction'] for c in cands])
    alpha = np.array([c.approach['alpha'] for c in cands])
    standoff = np.array([c.approach['standoff'] for c in cands])
    angles = geometry.angle_between(direction, -normal)
    assert np.all(angles <= params.alpha_max + 1e-9)
    assert np.allclose(angles, alpha, atol=1e-7)
    assert alpha.max() > 0.5  # the cone is used, not only the normal
    _, distance, _ = trimesh.proximity.closest_point(obj.mesh, point)
    assert np.all(distance < 1e-6)
    assert set(np.round(standoff, 6)) <= {0.01, 0.02}
    for c, p, d, s in zip(cands, point, direction, standoff):
        m = c.pose.matrix()
        assert c.pose.frame_id == 'object'
        assert np.allclose(m[:3, 2], d)  # hand +z is the approach direction
        palm = m[:3, 3] + HAND.palm_offset * m[:3, 2]
        assert np.linalg.norm(p - palm) == pytest.approx(s)
        assert np.allclose(geometry.unit(p - palm), d)
        assert c.preshape == HAND.preshapes[c.preshape_index]
        assert c.object_id == 'duck' and c.hand == 'stand_in'


def test_rolls_turn_the_hand_about_the_approach_axis(cube):
    params = Thesis(alpha_max=0.0, max_candidates=None, standoffs=(0.01,),
                             rolls=(0.0, np.pi / 2))
    cands = generate_candidates(cube, SimpleNamespace(name='h', palm_offset=0.0, preshapes=[]),
                                params)
    first, second = cands[0], cands[1]
    assert np.allclose(first.approach['surface_point'], second.approach['surface_point'])
    m0, m1 = first.pose.matrix()[:3, :3], second.pose.matrix()[:3, :3]
    assert np.allclose(m1[:, 0], m0[:, 1]) and np.allclose(m1[:, 2], m0[:, 2])
    assert first.preshape == {} and first.preshape_index == 0


def test_random_sampling_avoids_hidden_faces():
    # The camera's lens sits on the housing's front face: the disc under it is inside the solid.
    camera = load_object('camera')
    cands = generate_candidates(camera, HAND, Thesis(method='random',
                                                              max_candidates=400), seed=2)
    points = np.array([c.approach['surface_point'] for c in cands])
    front = camera.bounds[0, 1] + 0.075  # housing depth 7.5 cm from the back
    under_lens = (np.abs(points[:, 1] - front) < 1e-9) & \
        (np.hypot(points[:, 0], points[:, 2] - 0.0475) < 0.034)
    assert len(cands) == 400
    assert not under_lens.any()


def test_bad_parameters_are_rejected(cube):
    for bad in [dict(delta=0.0), dict(alpha_max=2.0), dict(standoffs=()), dict(method='grid'),
                dict(max_candidates=0), dict(n_directions=0)]:
        with pytest.raises(InputError):
            generate_candidates(cube, HAND, Thesis(**bad))


def test_as_row_gives_the_candidate_table_columns(cube):
    cand = generate_candidates(cube, HAND, Thesis(max_candidates=5), seed=0)[0]
    row = cand.as_row()
    assert row['candidate_id'] == cand.id and row['hand'] == 'stand_in'
    assert [row[k] for k in ('pose_x', 'pose_y', 'pose_z')] == list(cand.pose.position)
    assert np.isclose(np.linalg.norm([row[k] for k in ('pose_qx', 'pose_qy', 'pose_qz',
                                                        'pose_qw')]), 1.0)
    assert {'preshape_index', 'alpha', 'standoff', 'roll'} <= set(row)


@pytest.mark.parametrize('method', ['rays', 'random'])
def test_up_keeps_only_approaches_from_above_or_level(cube, method):
    cap = None if method == 'rays' else 400
    free = generate_candidates(cube, HAND, Thesis(method=method, max_candidates=cap), seed=1)
    up = np.array([0.0, 0.6, 0.8])   # the support's normal, tilted in the object frame
    above = generate_candidates(cube, HAND, Thesis(method=method, max_candidates=cap,
                                                   up=tuple(up)), seed=1)
    rise = np.array([c.approach['direction'] @ up for c in above])
    assert len(above) and (rise <= 0.2 + 1e-12).all()
    # exactly the unrestricted candidates that satisfy the rule (the full product of rays)
    if method == 'rays':
        assert len(above) == sum(c.approach['direction'] @ up <= 0.2 for c in free)
    assert above[0].id.split('-')[0] != free[0].id.split('-')[0]   # other settings, other ids
    with pytest.raises(InputError, match='up'):
        Thesis(up=(0.0, 0.0, 0.0)).validate()
