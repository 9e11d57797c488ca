from math import factorial

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from graspq_core.metrics.wrench_space import (hull_volume, is_flat, primitive_wrenches,
                                              wrench_hull)


def test_cross_polytope_by_hand():
    # Hull of +-e_k in 6-D: facets s . x = 1 with s in {+-1}^6, at distance 1 / sqrt(6).
    w = np.vstack([np.eye(6), -np.eye(6)])
    closure, qc1, volume = wrench_hull(w)
    assert closure
    assert qc1 == pytest.approx(1 / np.sqrt(6) / np.sqrt(2))
    assert volume == pytest.approx(2 ** 6 / factorial(6))
    assert hull_volume(w) == pytest.approx(volume)


def test_shifted_cross_polytope_leaves_the_origin_outside():
    w = np.vstack([np.eye(6), -np.eye(6)]) + 2.0
    closure, qc1, volume = wrench_hull(w)
    assert not closure and qc1 == 0.0
    assert volume == pytest.approx(2 ** 6 / factorial(6))


def test_flat_wrench_set_is_not_in_closure():
    rng = np.random.default_rng(0)
    w = rng.normal(size=(30, 6))
    w[:, 5] = w[:, :5] @ rng.normal(size=5)          # rank 5
    assert is_flat(w)
    assert wrench_hull(w) == (False, 0.0, 0.0)


def test_primitive_wrenches_are_cone_edges_with_scaled_torques():
    points = np.array([[0.1, 0.0, 0.0], [-0.1, 0.0, 0.0]])
    normals = np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    w = primitive_wrenches(points, normals, np.zeros(3), 0.2, friction=0.5, cone_edges=6)
    assert w.shape == (12, 6)
    forces = w[:, :3]
    assert np.allclose(np.linalg.norm(forces, axis=1), 1.0)
    along = np.einsum('ij,ij->i', forces, np.repeat(normals, 6, axis=0))
    assert np.allclose(along, 1 / np.sqrt(1 + 0.5 ** 2))       # on the cone of half-angle atan mu
    torques = np.cross(np.repeat(points, 6, axis=0), forces) / 0.2
    assert np.allclose(w[:, 3:], torques)


def test_frictionless_cone_collapses_to_the_normal():
    points = np.array([[0.0, 0.0, 1.0]])
    w = primitive_wrenches(points, -points, np.zeros(3), 1.0, friction=0.0, cone_edges=4)
    assert np.allclose(w[:, :3], [[0.0, 0.0, -1.0]] * 4)


def test_two_contacts_are_never_in_force_closure():
    points = np.array([[0.0, 0.0, 0.05], [0.0, 0.0, -0.05]])
    w = primitive_wrenches(points, -points, np.zeros(3), 0.05, friction=1.0)
    assert is_flat(w)                                 # no torque about the contact line
    assert wrench_hull(w) == (False, 0.0, 0.0)


def test_equatorial_three_finger_grasp_is_in_force_closure(equilateral):
    points, normals = equilateral(radius=0.04)
    closure, qc1, volume = wrench_hull(primitive_wrenches(points, normals, np.zeros(3), 0.04))
    assert closure and qc1 > 0 and volume > 0
    frictionless = primitive_wrenches(points, normals, np.zeros(3), 0.04, friction=0.0)
    assert not wrench_hull(frictionless)[0]


def test_four_spread_contacts_on_a_sphere_are_in_force_closure(tetrahedron):
    points, normals = tetrahedron
    closure, qc1, _ = wrench_hull(primitive_wrenches(points, normals, np.zeros(3), 1.0))
    assert closure and qc1 > 0.01


def test_more_friction_never_lowers_qc1(tetrahedron):
    points, normals = tetrahedron
    values = [wrench_hull(primitive_wrenches(points, normals, np.zeros(3), 1.0, friction=mu))[1]
              for mu in (0.2, 0.4, 0.8)]
    assert values[0] < values[1] < values[2]


def test_fast_hull_agrees_with_scipy_default(random_grasp):
    rng = np.random.default_rng(7)
    for n in (3, 4, 5):
        for _ in range(4):
            g = random_grasp(rng, n, with_hand=False)
            normals = g['normals'] / np.linalg.norm(g['normals'], axis=1, keepdims=True)
            w = primitive_wrenches(g['points'], normals, g['center'], g['distance_max'])
            reference = ConvexHull(w)
            distance = -reference.equations[:, -1].max()
            closure, qc1, volume = wrench_hull(w)
            assert closure == (distance > 1e-10)
            assert qc1 == pytest.approx(max(distance, 0) / np.sqrt(2) if closure else 0.0,
                                        rel=1e-9, abs=1e-13)
            assert volume == pytest.approx(reference.volume, rel=1e-9)


def test_symmetric_grasps_compatible_with_the_cone_are_frame_free():
    from scipy.spatial.transform import Rotation
    from graspq_core.metrics import evaluate_grasp
    octahedron = np.vstack([np.eye(3), -np.eye(3)])         # four-fold, as the 8-edge cone
    angles = np.radians([90.0, 210.0, 330.0])
    equilateral = np.stack([np.cos(angles), np.sin(angles), np.zeros(3)], axis=1)
    for points in (octahedron, equilateral):
        values = []
        for seed in range(3):
            rot = Rotation.random(random_state=seed).as_matrix()
            res = evaluate_grasp(points @ rot.T, -points @ rot.T, np.zeros(3), 1.0,
                                 volume_max=1.0)
            values.append((res.raw['QC1'], res.raw['QC2']))
        assert np.allclose(values, values[0], rtol=1e-9)


def test_no_direction_is_closer_than_the_nearest_facet(tetrahedron):
    # The support of CW in any unit direction u, max_k w_k . u, is never below the inscribed radius.
    points, normals = tetrahedron
    w = primitive_wrenches(points, normals, np.zeros(3), 1.0)
    _, qc1, _ = wrench_hull(w)
    u = np.random.default_rng(0).normal(size=(20000, 6))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    support = (u @ w.T).max(axis=1)
    assert support.min() >= qc1 * np.sqrt(2) - 1e-12
    nearest = ConvexHull(w).equations
    nearest = nearest[np.argmax(nearest[:, -1]), :6]
    assert (w @ nearest).max() == pytest.approx(qc1 * np.sqrt(2))  # attained at that facet
