import numpy as np
import pytest

from graspq_core.metrics import evaluate_grasp
from graspq_core.metrics.frames import contact_frames
from graspq_core.metrics.grasp_matrix import grasp_matrix_from_frames
from graspq_core.metrics.hand_configuration import (grasp_jacobian_from_svd, hand_jacobian,
                                                    inverse_condition, posture_metric)
from graspq_core.types import Joint


def test_qd1_is_one_mid_range_and_zero_at_the_limits():
    lower, upper = np.array([0.0, -1.0]), np.array([2.0, 3.0])
    assert posture_metric([1.0, 1.0], lower, upper) == pytest.approx(1.0)
    assert posture_metric([0.0, 3.0], lower, upper) == pytest.approx(0.0)
    assert posture_metric([2.0, -1.0], lower, upper) == pytest.approx(0.0)


def test_qd1_by_hand_and_clipped_beyond_the_limits():
    # joint 0 halfway between middle and upper: ((1.5 - 1) / 1)^2 = 0.25; joint 1 mid-range.
    assert posture_metric([1.5, 1.0], [0.0, 0.0], [2.0, 2.0]) == pytest.approx(1 - 0.25 / 2)
    assert posture_metric([2.5], [0.0], [2.0]) == pytest.approx(0.0)


def _naive_jacobian(points, frames, joints, contact_joints):
    rows = []
    for i, c in enumerate(points):
        block = np.zeros((3, len(joints)))
        for j, joint in enumerate(joints):
            if j in contact_joints[i]:
                z = np.asarray(joint.axis) / np.linalg.norm(joint.axis)
                d = np.cross(z, c - joint.origin) if joint.type == 'revolute' else z
                block[:, j] = frames[i].T @ d
        rows.append(block)
    return np.vstack(rows)


def test_hand_jacobian_matches_the_definition(random_grasp):
    rng = np.random.default_rng(0)
    g = random_grasp(rng, 3)
    g['joints'][1] = Joint('p', 'prismatic', np.zeros(3), np.array([0.0, 1.0, 1.0]), 0.1, 0, 1)
    normals = g['normals'] / np.linalg.norm(g['normals'], axis=1, keepdims=True)
    frames = contact_frames(g['points'], normals, g['center'], g['distance_max'])
    origin = np.array([j.origin for j in g['joints']])
    axis = np.array([j.axis for j in g['joints']], float)
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    revolute = np.array([j.type == 'revolute' for j in g['joints']])
    mask = np.zeros((3, len(g['joints'])), bool)
    for i, chain in enumerate(g['contact_joints']):
        mask[i, list(chain)] = True
    jac = hand_jacobian(g['points'], frames, origin, axis, revolute, mask)
    assert np.allclose(jac, _naive_jacobian(g['points'], frames, g['joints'],
                                            g['contact_joints']))


def _equilateral_hand(radius):
    # A prismatic joint along x and a revolute joint about z through p, each moving all contacts.
    return [Joint('slide', 'prismatic', np.zeros(3), np.array([1.0, 0.0, 0.0]), 0.0, -1, 1),
            Joint('turn', 'revolute', np.zeros(3), np.array([0.0, 0.0, 1.0]), 0.0, -1, 1)]


def test_qd2_by_hand(equilateral):
    # With the contacts centred on p at radius rho: G_J = [e_x, rho e_rz], so QD2 = rho (rho < 1).
    rho = 0.5
    points, normals = equilateral(radius=rho)
    res = evaluate_grasp(points, normals, np.zeros(3), rho, joints=_equilateral_hand(rho),
                         contact_joints=[(0, 1)] * 3)
    assert res.raw['QD2'] == pytest.approx(rho)
    assert res.raw['QD1'] == pytest.approx(1.0)


def test_parallel_columns_give_qd2_zero(equilateral):
    points, normals = equilateral(radius=0.5)
    joints = [_equilateral_hand(0.5)[0]] * 2
    res = evaluate_grasp(points, normals, np.zeros(3), 0.5, joints=joints,
                         contact_joints=[(0, 1)] * 3)
    assert res.raw['QD2'] == pytest.approx(0.0, abs=1e-12)


def test_joint_moving_no_contact_gives_qd2_zero(equilateral):
    points, normals = equilateral(radius=0.5)
    res = evaluate_grasp(points, normals, np.zeros(3), 0.5, joints=_equilateral_hand(0.5),
                         contact_joints=[(0,), (0,), (0,)])
    assert res.raw['QD2'] == 0.0


def test_qd2_does_not_depend_on_the_tangent_pair(random_grasp):
    rng = np.random.default_rng(1)
    g = random_grasp(rng, 4)
    normals = g['normals'] / np.linalg.norm(g['normals'], axis=1, keepdims=True)
    origin = np.array([j.origin for j in g['joints']])
    axis = np.array([j.axis for j in g['joints']])
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    mask = np.zeros((4, len(g['joints'])), bool)
    for i, chain in enumerate(g['contact_joints']):
        mask[i, list(chain)] = True
    values = []
    for tangents in (None, rng.normal(size=(4, 3))):
        frames = contact_frames(g['points'], normals, g['center'], g['distance_max'], tangents)
        gm = grasp_matrix_from_frames(g['points'], frames, g['center'], g['distance_max'])
        u, s, vt = np.linalg.svd(gm, full_matrices=False)
        jac = hand_jacobian(g['points'], frames, origin, axis, np.ones(len(axis), bool), mask)
        gj = grasp_jacobian_from_svd(u, s, vt, jac)
        assert np.allclose(gj, np.linalg.pinv(gm).T @ jac)
        values.append(gj)
    assert np.allclose(values[0], values[1])


def test_inverse_condition_of_simple_matrices():
    assert inverse_condition(np.diag([2.0, 1.0])) == pytest.approx(0.5)
    assert inverse_condition(np.zeros((6, 3))) == 0.0
    assert inverse_condition(np.eye(6)[:, :2] * 3) == pytest.approx(1.0)
