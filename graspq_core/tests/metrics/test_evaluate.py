import math

import numpy as np
import pytest

from graspq_core.errors import InputError
from graspq_core.metrics import METRIC_NAMES, Normalizer, evaluate_batch, evaluate_grasp
from graspq_core.metrics import evaluate as evaluate_module


def test_equilateral_grasp_end_to_end(equilateral):
    points, normals = equilateral(radius=0.04)
    res = evaluate_grasp(points, normals, np.zeros(3), 0.04, area_max=0.01, volume_max=1.0)
    raw = res.raw
    assert tuple(raw) == METRIC_NAMES
    assert raw['QB1'] == pytest.approx(1.0) and raw['QB3'] == pytest.approx(1.0)
    assert raw['QB2'] == pytest.approx(3 * np.sqrt(3) / 4 * 0.04 ** 2 / 0.01)
    assert res.polygon_area == pytest.approx(3 * np.sqrt(3) / 4 * 0.04 ** 2)
    assert res.force_closure and raw['QC1'] > 0
    assert raw['QC2'] == pytest.approx(res.hull_volume)
    assert math.isnan(raw['QD1']) and math.isnan(raw['QD2'])
    assert res.grade['QB3'] == 'great' and res.grade['QD1'] is None
    assert res.normalized['QB1'] == pytest.approx((1 - 0.2764) / (0.8423 - 0.2764))


def test_missing_inputs_leave_their_metrics_undefined(tetrahedron):
    points, normals = tetrahedron
    res = evaluate_grasp(points, normals, np.zeros(3), 1.0)
    nan = [name for name, v in res.raw.items() if math.isnan(v)]
    assert nan == ['QB2', 'QC2', 'QD1', 'QD2']
    out = res.to_dict()
    assert out['QB2'] is None and out['normalized']['QC2'] is None and out['grade']['QD1'] is None
    assert out['force_closure'] is True and out['QC1'] > 0


def test_two_contacts():
    points = np.array([[0.0, 0.0, 0.05], [0.0, 0.0, -0.05]])
    res = evaluate_grasp(points, -points, np.zeros(3), 0.05, area_max=1.0, volume_max=1.0)
    assert not res.force_closure
    assert res.raw['QC1'] == 0.0 and res.raw['QC2'] == 0.0
    assert math.isnan(res.raw['QB2']) and math.isnan(res.raw['QB3'])
    assert res.raw['QA1'] == pytest.approx(0.0, abs=1e-12)


def test_collinear_contacts_are_flat():
    points = np.outer([-1.0, 0.0, 1.0], [0.03, 0.0, 0.0]) + [0.0, 0.0, 0.01]
    normals = np.array([[0, 0, -1.0]] * 3)
    res = evaluate_grasp(points, normals, np.zeros(3), 0.05, area_max=1.0, volume_max=1.0)
    assert res.raw['QB2'] == 0.0 and res.raw['QB3'] == 0.0
    assert res.raw['QC1'] == 0.0 and res.raw['QC2'] == 0.0 and not res.force_closure


def test_coincident_contacts_are_evaluated(tetrahedron):
    points, normals = tetrahedron
    points = np.vstack([points, points[:1]])
    normals = np.vstack([normals, normals[:1]])
    res = evaluate_grasp(points, normals, np.zeros(3), 1.0)
    assert res.force_closure and np.isfinite(res.raw['QB3'])


def test_custom_thresholds_change_only_normalised_values(tetrahedron):
    points, normals = tetrahedron
    custom = Normalizer('range').fit({'QA1': [0.0, 10.0]})
    a = evaluate_grasp(points, normals, np.zeros(3), 1.0)
    b = evaluate_grasp(points, normals, np.zeros(3), 1.0, normalizer=custom)
    assert np.array_equal(a.values, b.values, equal_nan=True)
    assert b.normalized['QA1'] == pytest.approx(a.raw['QA1'] / 10)
    assert math.isnan(b.normalized['QB1'])


def test_batch_matches_single_grasps_and_keeps_going_after_a_bad_one(random_grasp):
    rng = np.random.default_rng(0)
    grasps = [random_grasp(rng, n) for n in (3, 4, 3, 6, 2, 5)]
    bad = dict(grasps[1], distance_max=-1.0)
    results = evaluate_batch(grasps[:2] + [bad] + grasps[2:], jobs=1)
    assert len(results) == 7
    assert 'distance_max' in results[2].error and results[2].to_dict() == {
        'error': results[2].error}
    good = results[:2] + results[3:]
    for grasp, res in zip(grasps, good):
        single = evaluate_grasp(**grasp)
        assert res.error is None
        assert np.allclose(res.values, single.values, equal_nan=True, rtol=1e-12, atol=0)
        assert res.force_closure == single.force_closure
    with pytest.raises(InputError, match='grasp 2'):
        evaluate_batch(grasps[:2] + [bad], jobs=1, errors='raise')


def test_batch_accepts_json_dicts(equilateral):
    points, normals = equilateral(radius=0.04)
    doc = {'contacts': [{'point': p.tolist(), 'normal': n.tolist()}
                        for p, n in zip(points, normals)],
           'object': {'center': [0, 0, 0], 'distance_max': 0.04}}
    json_res, array_res = evaluate_batch([doc, dict(points=points, normals=normals,
                                                    center=np.zeros(3), distance_max=0.04)])
    assert np.array_equal(json_res.values, array_res.values, equal_nan=True)
    assert evaluate_batch([]) == []


def test_process_pool_gives_the_same_results(random_grasp, monkeypatch):
    rng = np.random.default_rng(1)
    grasps = [random_grasp(rng, n) for n in (3, 4) * 6]
    grasps[5] = {'points': [[0, 0, 0]]}                     # caught in the parent
    grasps[7] = dict(grasps[7], normals=np.zeros((4, 3)))   # caught in a worker
    monkeypatch.setattr(evaluate_module, 'PARALLEL_MIN', 1)
    monkeypatch.setattr(evaluate_module, 'COLD_POOL_MIN', 1)
    serial = evaluate_batch(grasps, jobs=1)
    parallel = evaluate_batch(grasps, jobs=2, chunk_size=3)
    for a, b in zip(serial, parallel):
        assert np.array_equal(a.values, b.values, equal_nan=True)
        assert a.error == b.error
    assert parallel[5].error and 'missing' in parallel[5].error
    assert parallel[7].error == 'normals[0] has zero length'


def test_small_batches_do_not_start_a_pool(random_grasp, monkeypatch):
    from graspq_core.metrics import parallel
    rng = np.random.default_rng(2)
    grasps = [random_grasp(rng, 3, with_hand=False) for _ in range(evaluate_module.PARALLEL_MIN)]
    monkeypatch.setattr(parallel, '_ENGINES', {})
    evaluate_batch(grasps, jobs=3)
    assert not parallel.has_pool(3)
