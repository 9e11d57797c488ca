import numpy as np
import pytest

from graspq_core import geometry


def test_unit_normalises_and_keeps_zero():
    v = geometry.unit([[3.0, 4.0, 0.0], [0.0, 0.0, 0.0]])
    assert np.allclose(v, [[0.6, 0.8, 0.0], [0.0, 0.0, 0.0]])


def test_perpendicular_is_orthogonal_unit():
    rng = np.random.default_rng(0)
    v = rng.normal(size=(50, 3))
    p = geometry.perpendicular(v)
    assert np.allclose(np.einsum('ij,ij->i', p, v), 0.0, atol=1e-12)
    assert np.allclose(np.linalg.norm(p, axis=1), 1.0)


def test_frames_from_z_are_rotations_with_given_z_and_roll():
    rng = np.random.default_rng(1)
    z = geometry.unit(rng.normal(size=(20, 3)))
    frames = geometry.frames_from_z(z, 0.0)
    assert np.allclose(frames[:, :, 2], z)
    assert np.allclose(np.linalg.det(frames), 1.0)
    assert np.allclose(frames @ frames.transpose(0, 2, 1), np.eye(3), atol=1e-12)
    turned = geometry.frames_from_z(z, np.pi / 2)
    # A quarter roll about z takes the old y axis to minus the new x axis.
    assert np.allclose(turned[:, :, 0], frames[:, :, 1])
    assert np.allclose(turned[:, :, 2], z)


def test_directions_in_cone_have_requested_angle():
    axes = np.tile([0.0, 0.0, -1.0], (4, 1))
    alphas = np.array([0.0, 0.3, 0.7, 1.0])
    d = geometry.directions_in_cone(axes, alphas, np.array([0.0, 1.0, 2.0, 3.0]))
    assert np.allclose(geometry.angle_between(d, axes), alphas)


def test_sample_cone_stays_inside_and_fills_cap():
    rng = np.random.default_rng(2)
    axes = geometry.unit(rng.normal(size=(2000, 3)))
    d, alphas, _ = geometry.sample_cone(axes, np.pi / 3, rng)
    angles = geometry.angle_between(d, axes)
    assert np.all(angles <= np.pi / 3 + 1e-9)
    assert np.allclose(angles, alphas)
    # Uniform over solid angle: cos(alpha) has mean (1 + cos(pi/3)) / 2 = 0.75.
    assert np.mean(np.cos(alphas)) == pytest.approx(0.75, abs=0.02)


def test_transform_points_matches_pose_matrix():
    rot = geometry.frames_from_z([[1.0, 0.0, 0.0]], 0.3)[0]
    m = geometry.transform(rot, [0.1, 0.2, 0.3])
    pose = geometry.matrix_to_pose(m, 'object')
    assert pose.frame_id == 'object'
    assert np.allclose(pose.matrix(), m)
    assert np.allclose(geometry.quaternion_from_matrix(rot), pose.quaternion)
    pts = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    assert np.allclose(geometry.transform_points(m, pts), [[0.1, 0.2, 0.3], [1.1, 0.2, 0.3]])
