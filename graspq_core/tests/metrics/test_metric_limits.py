"""The metrics' input contract at its edges: caps, strict numbers, extreme lengths, big grasps."""

import time
import tracemalloc

import numpy as np
import pytest

from graspq_core.errors import InputError
from graspq_core.metrics import evaluate_grasp, evaluate_input
from graspq_core.metrics.inputs import MAX_CONE_EDGES, MAX_CONTACTS, MAX_FRICTION
from graspq_core.metrics.wrench_space import (ACTIVE_MAX_WRENCHES, FULL_HULL_MAX_WRENCHES,
                                              WrenchHullError, _hull, primitive_wrenches,
                                              wrench_hull)

TETRA = np.array([[0.05, 0, 0], [-0.025, 0.0433, 0], [-0.025, -0.0433, 0], [0, 0, 0.05]])


def _doc(**changes):
    doc = {'contacts': [{'point': list(p), 'normal': list(-p)} for p in TETRA],
           'object': {'center': [0, 0, 0], 'distance_max': 0.1}}
    doc.update(changes)
    return doc


@pytest.mark.parametrize('scale', [1e300, 1e-300, 7.0, 1e-150])
def test_a_normal_of_any_nonzero_length_gives_the_same_metrics(scale):
    normals = -TETRA.copy()
    normals[0] *= scale
    ref = evaluate_grasp(TETRA, -TETRA, np.zeros(3), 0.1)
    res = evaluate_grasp(TETRA, normals, np.zeros(3), 0.1)
    assert res.force_closure == ref.force_closure
    assert np.allclose(res.values, ref.values, equal_nan=True, rtol=1e-12)


@pytest.mark.parametrize('contact, message', [
    ({'point': ['0.05', 0, 0], 'normal': [-1, 0, 0]}, 'must be numbers'),
    ({'point': [True, 0, 0], 'normal': [-1, 0, 0]}, 'must be numbers'),
    ({'point': [0.05, 0, 0], 'normal': [-1, None, 0]}, 'must be numbers'),
    ({'point': [0.05, 0, 0], 'normal': [[-1], 0, 0]}, 'must be'),
    ({'point': [10 ** 401, 0, 0], 'normal': [-1, 0, 0]}, 'finite'),
    ({'point': [1e300, 0, 0], 'normal': [-1, 0, 0]}, 'out of range'),
    ({'point': [0.05, 0, 0], 'normal': [0, 0, 0]}, 'zero length'),
])
def test_coordinates_are_numbers_in_range(contact, message):
    doc = _doc()
    doc['contacts'][0] = contact
    with pytest.raises(InputError, match=message) as info:
        evaluate_input(doc)
    assert '\n' not in str(info.value)


@pytest.mark.parametrize('changes, message', [
    (dict(cone_edges=MAX_CONE_EDGES + 1), 'cone_edges must be in'),
    (dict(cone_edges=10 ** 7), 'cone_edges must be in'),
    (dict(cone_edges=True), 'cone_edges must be an integer'),
    (dict(friction=MAX_FRICTION * 2), 'friction must be <='),
    (dict(friction=1e200), 'friction must be <='),
    (dict(friction='0.4'), 'friction must be a number'),
    (dict(object={'center': [0, 0, 0], 'distance_max': 10 ** 401}), 'distance_max'),
    (dict(object={'center': [0, 0, 0], 'distance_max': False}), 'distance_max'),
])
def test_parameters_out_of_their_range_are_refused(changes, message):
    with pytest.raises(InputError, match=message):
        evaluate_input(_doc(**changes))


def test_more_contacts_than_the_cap_are_refused_before_any_work():
    points = np.zeros((MAX_CONTACTS + 1, 3))
    start = time.perf_counter()
    with pytest.raises(InputError, match=f'at most {MAX_CONTACTS} contacts'):
        evaluate_grasp(points, points + 1.0, np.zeros(3), 0.1)
    doc = _doc(contacts=[{'point': [0, 0, 0], 'normal': [1, 0, 0]}] * (MAX_CONTACTS + 1))
    with pytest.raises(InputError, match='at most'):
        evaluate_input(doc)
    assert time.perf_counter() - start < 5.0


def _finger_pads(n, seed=1):
    """n contacts on three 1.5 cm finger pads around a 4 cm cylinder, normals inwards."""
    rng = np.random.default_rng(seed)
    points, normals = [], []
    for k in range(3):
        m = n // 3 + (k < n % 3)
        angle = 2 * np.pi * k / 3 + rng.uniform(-0.2, 0.2, m)
        z = rng.uniform(-0.0075, 0.0075, m)
        radial = np.stack([np.cos(angle), np.sin(angle), np.zeros(m)], axis=1)
        points.append(0.04 * radial + np.stack([np.zeros(m), np.zeros(m), z], axis=1))
        normals.append(-radial)
    return np.vstack(points), np.vstack(normals)


def test_ten_thousand_contacts_in_seconds_and_linear_memory():
    points, normals = _finger_pads(10_000)
    tracemalloc.start()
    start = time.perf_counter()
    res = evaluate_grasp(points, normals, np.zeros(3), 0.06, area_max=0.01, volume_max=1.0)
    elapsed = time.perf_counter() - start
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert res.force_closure and res.raw['QC1'] > 0
    assert 0 < res.raw['QB2'] < 1 and 0 < res.raw['QB3'] <= 1
    assert np.isnan(res.raw['QC2'])  # beyond FULL_HULL_MAX_WRENCHES: no volume, no guess
    assert elapsed < 60.0
    assert peak < 600 * 2 ** 20, f'{peak / 2 ** 20:.0f} MiB'


def test_the_active_set_matches_the_full_hull():
    # 80 contacts (640 wrenches): above the full-hull limit; the exact full hull for reference
    points, normals = _finger_pads(80, seed=4)
    w = primitive_wrenches(points, normals, np.zeros(3), 0.06)
    assert len(w) > FULL_HULL_MAX_WRENCHES
    closure, qc1, volume = wrench_hull(w)
    full = _hull(w)
    distance = -full.equations[:, -1].max()
    assert closure and np.isnan(volume)
    assert qc1 == pytest.approx(distance / np.sqrt(2), rel=1e-9)


def test_a_shifted_set_leaves_the_origin_outside_in_the_active_set_too():
    points, normals = _finger_pads(80, seed=4)
    w = primitive_wrenches(points, normals, np.zeros(3), 0.06) + np.array([3.0, 0, 0, 0, 0, 0])
    assert wrench_hull(w)[:2] == (False, 0.0)


def test_a_hull_too_complex_is_an_error_not_a_missing_force_closure(monkeypatch):
    from graspq_core.metrics import wrench_space
    # contacts all over a sphere: every wrench is a hull vertex; a lower cap keeps the test quick
    monkeypatch.setattr(wrench_space, 'ACTIVE_MAX_WRENCHES', 160)
    assert ACTIVE_MAX_WRENCHES >= 160
    rng = np.random.default_rng(0)
    v = rng.normal(size=(150, 3))
    v /= np.linalg.norm(v, axis=1)[:, None]
    w = primitive_wrenches(0.05 * v, -v, np.zeros(3), 0.1)
    with pytest.raises(WrenchHullError, match='more than 160'):
        wrench_hull(w)
