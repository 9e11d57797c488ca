"""Rigid motions, contact order, tangent pair and uniform scaling leave the metrics unchanged."""

import dataclasses

import numpy as np
from hypothesis import HealthCheck, given, settings, strategies as st
from scipy.spatial.transform import Rotation

from graspq_core.metrics import evaluate_grasp

# The random_grasp fixture is a pure factory, so sharing it across examples is safe.
SETTINGS = settings(max_examples=20, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])
seeds = st.integers(0, 2 ** 32 - 1)
contacts = st.integers(2, 6)


def _close(a, b):
    assert a.force_closure == b.force_closure
    assert np.allclose(a.values, b.values, rtol=1e-6, atol=1e-9, equal_nan=True), (
        a.raw, b.raw)


def _move_joints(joints, func_point, func_dir):
    return [dataclasses.replace(j, origin=func_point(np.asarray(j.origin)),
                                axis=func_dir(np.asarray(j.axis))) for j in joints]


@SETTINGS
@given(seed=seeds, n=contacts, turn=seeds, shift=st.tuples(*[st.floats(-2, 2)] * 3))
def test_rigid_motion(random_grasp, seed, n, turn, shift):
    g = random_grasp(np.random.default_rng(seed), n)
    rot = Rotation.random(random_state=turn).as_matrix()
    shift = np.array(shift)
    moved = dict(g, points=g['points'] @ rot.T + shift, normals=g['normals'] @ rot.T,
                 center=g['center'] @ rot.T + shift,
                 joints=_move_joints(g['joints'], lambda p: rot @ p + shift, lambda d: rot @ d))
    _close(evaluate_grasp(**g), evaluate_grasp(**moved))


@SETTINGS
@given(seed=seeds, n=contacts, order=seeds)
def test_contact_and_joint_order(random_grasp, seed, n, order):
    g = random_grasp(np.random.default_rng(seed), n)
    rng = np.random.default_rng(order)
    perm = rng.permutation(n)
    jperm = rng.permutation(len(g['joints']))           # new joint k is old joint jperm[k]
    old_to_new = np.argsort(jperm)
    shuffled = dict(g, points=g['points'][perm], normals=g['normals'][perm],
                    joints=[g['joints'][k] for k in jperm],
                    contact_joints=[tuple(int(old_to_new[j]) for j in g['contact_joints'][i])
                                    for i in perm])
    _close(evaluate_grasp(**g), evaluate_grasp(**shuffled))


@SETTINGS
@given(seed=seeds, n=contacts, scale=st.floats(0.01, 100))
def test_uniform_scaling(random_grasp, seed, n, scale):
    g = random_grasp(np.random.default_rng(seed), n)
    scaled = dict(g, points=g['points'] * scale, center=g['center'] * scale,
                  distance_max=g['distance_max'] * scale, area_max=g['area_max'] * scale ** 2,
                  joints=_move_joints(g['joints'], lambda p: p * scale, lambda d: d))
    _close(evaluate_grasp(**g), evaluate_grasp(**scaled))


@SETTINGS
@given(seed=seeds, n=contacts, factor=st.floats(0.1, 10))
def test_normal_length(random_grasp, seed, n, factor):
    g = random_grasp(np.random.default_rng(seed), n)
    _close(evaluate_grasp(**g), evaluate_grasp(**dict(g, normals=g['normals'] * factor)))
