import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from graspq_core.metrics.frames import canonical_tangents, contact_frames
from graspq_core.metrics.grasp_matrix import grasp_matrix, qa_metrics, skew


def naive_grasp_matrix(points, normals, tangents, center, rho):
    blocks = []
    for c, n, t in zip(points, normals, tangents):
        t = t - t.dot(n) * n
        t /= np.linalg.norm(t)
        r = np.column_stack([n, t, np.cross(n, t)])
        blocks.append(np.vstack([r, np.cross(c - center, r.T).T / rho]))
    return np.hstack(blocks)


def test_skew_is_the_cross_product():
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=(2, 3))
    assert np.allclose(skew(a) @ b, np.cross(a, b))


def test_grasp_matrix_matches_the_block_formula():
    rng = np.random.default_rng(1)
    points, normals, tangents = rng.normal(size=(3, 4, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    center = rng.normal(size=3)
    g = grasp_matrix(points, normals, center, 0.7, tangents=tangents)
    assert g.shape == (6, 12)
    assert np.allclose(g, naive_grasp_matrix(points, normals, tangents, center, 0.7))


def test_contact_frames_are_rotations_with_the_normal_first():
    rng = np.random.default_rng(2)
    points = rng.normal(size=(5, 3))
    normals = rng.normal(size=(5, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    frames = contact_frames(points, normals, np.zeros(3), 2.0)
    assert np.allclose(frames @ np.swapaxes(frames, -1, -2), np.eye(3))
    assert np.allclose(np.linalg.det(frames), 1.0)
    assert np.allclose(frames[..., 0], normals)


def test_canonical_tangent_points_towards_the_reference_point():
    points = np.array([[1.0, 0.0, 0.0]])
    normals = np.array([[0.0, 0.0, 1.0]])
    t = canonical_tangents(points, normals, np.array([0.0, 0.0, 0.5]), 1.0)
    assert np.allclose(t, [[-1.0, 0.0, 0.0]])


def test_equilateral_grasp_singular_values_by_hand(equilateral):
    # G G^T = diag(3 I, (3 r^2 I - sum r r^T) / rho^2) = diag(3, 3, 3, 1.5, 1.5, 3) for r = rho.
    points, normals = equilateral(radius=1.0)
    s = np.linalg.svd(grasp_matrix(points, normals, np.zeros(3), 1.0), compute_uv=False)
    assert np.allclose(np.sort(s ** 2), [1.5, 1.5, 3, 3, 3, 3])
    qa1, qa2, qa3 = qa_metrics(points, normals, np.zeros(3), 1.0)
    assert qa1 == pytest.approx(np.sqrt(1.5))
    assert qa2 == pytest.approx(13.5)
    assert qa3 == pytest.approx(np.sqrt(0.5))


def test_single_contact_is_rank_three():
    # A^T A = I + (|r|^2 I - r r^T) / rho^2: singular values 1, sqrt(2), sqrt(2) for |r| = rho.
    points = np.array([[0.0, 0.0, 2.0]])
    normals = np.array([[0.0, 0.0, -1.0]])
    qa1, qa2, qa3 = qa_metrics(points, normals, np.zeros(3), 2.0)
    assert qa1 == 0.0 and qa3 == 0.0
    assert qa2 == pytest.approx(2.0)


def test_two_contacts_leave_the_rotation_about_their_line_free():
    points = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]])
    qa1, qa2, qa3 = qa_metrics(points, -points, np.zeros(3), 1.0)
    assert qa1 < 1e-12 and qa3 < 1e-12
    s = np.linalg.svd(grasp_matrix(points, -points, np.zeros(3), 1.0), compute_uv=False)
    assert qa2 == pytest.approx(np.prod(s[:5]))       # the zero singular value is left out


def test_qa_does_not_depend_on_the_tangent_pair():
    rng = np.random.default_rng(3)
    points = rng.normal(size=(4, 3))
    normals = rng.normal(size=(4, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    s = [np.linalg.svd(grasp_matrix(points, normals, np.zeros(3), 1.5, tangents=t),
                       compute_uv=False) for t in (None, rng.normal(size=(4, 3)))]
    assert np.allclose(s[0], s[1])


def test_stacked_grasps_match_one_at_a_time():
    rng = np.random.default_rng(4)
    points = rng.normal(size=(6, 3, 3))
    normals = rng.normal(size=(6, 3, 3))
    normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
    centers = rng.normal(size=(6, 3))
    rho = rng.uniform(1, 2, 6)
    stacked = np.array(qa_metrics(points, normals, centers, rho))
    single = np.array([qa_metrics(points[b], normals[b], centers[b], rho[b]) for b in range(6)]).T
    assert np.allclose(stacked, single)


def test_rotating_the_grasp_keeps_the_singular_values():
    rng = np.random.default_rng(5)
    points = rng.normal(size=(3, 3))
    normals = rng.normal(size=(3, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    rot = Rotation.random(random_state=6).as_matrix()
    a = qa_metrics(points, normals, np.zeros(3), 2.0)
    b = qa_metrics(points @ rot.T + 1.0, normals @ rot.T, np.ones(3), 2.0)
    assert np.allclose(a, b)
