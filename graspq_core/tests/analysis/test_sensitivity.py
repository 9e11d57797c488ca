from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from graspq_core.analysis.perturbation import perturb_pose
from graspq_core.analysis.sensitivity import (
    SensitivityRun, gsi_n_by_group, run_sensitivity, sensitivity_indices)
from graspq_core.errors import InputError
from graspq_core.types import Pose

NAMES = ('flat', 'x', 'tilt')
RANGES = {'flat': (0.0, 1.0), 'x': (0.0, 0.1), 'tilt': (0.0, 0.5)}


def test_metric_the_perturbations_do_not_change_has_zero_gsi_n():
    rng = np.random.default_rng(0)
    ref = rng.uniform(0, 1, (6, 2))
    variations = [np.column_stack([np.full(9, r[0]), r[1] + rng.normal(0, 0.1, 9)]) for r in ref]
    res = sensitivity_indices(ref, variations, {'c': (0, 1), 'v': (0, 1)}, ['c', 'v'])
    assert res.gsi_n['c'] == pytest.approx(0.0, abs=1e-12)
    assert res.gsi_n['v'] == pytest.approx(10.0, rel=0.35)
    assert res.counts.loc[('all', 'unchanged'), 'c'] == 54


def test_known_values_rms_and_literal():
    ref = np.array([[1.0], [3.0]])
    variations = [np.array([[2.0], [0.0]]), np.array([[3.0], [5.0], [1.0], [3.0]])]
    objects = ['a', 'b']
    rms = sensitivity_indices(ref, variations, {'m': (0.0, 4.0)}, ['m'], objects)
    # sigma_1 = sqrt((1 + 1) / 2) = 1; sigma_2 = sqrt((0 + 4 + 4 + 0) / 4) = sqrt(2)
    assert rms.sigma[:, 0] == pytest.approx([1.0, np.sqrt(2)])
    assert rms.gsi['m'] == pytest.approx((1 + np.sqrt(2)) / 2)
    assert rms.gsi_n['m'] == pytest.approx(100 * (1 + np.sqrt(2)) / 8)
    literal = sensitivity_indices(ref, variations, {'m': (0.0, 4.0)}, ['m'], objects,
                                  form='literal')
    assert literal.sigma[:, 0] == pytest.approx([np.sqrt(2) / 2, np.sqrt(8) / 4])
    # median of the references is 2: reference 2 is good, reference 1 bad
    split = rms.split['m']
    assert split[('good', 'all')] == pytest.approx(100 * np.sqrt(2) / 4)
    assert split[('bad', 'all')] == pytest.approx(100 * 1 / 4)
    assert split[('good', 'improve')] == pytest.approx(100 * 2 / 4)   # only +2
    assert split[('all', 'worsen')] == pytest.approx(100 * (1 + 2) / 2 / 4)
    counts = rms.counts['m']
    assert counts[('good', 'references')] == 1 and counts[('bad', 'references')] == 1
    assert counts[('all', 'improve')] == 2 and counts[('all', 'worsen')] == 2
    assert counts[('all', 'unchanged')] == 2
    assert rms.n_variations == 6 and rms.n_discarded == 0


def test_objects_weigh_equally_and_masks_discard():
    ref = np.zeros((3, 1))
    variations = [np.array([[1.0]]), np.array([[1.0]]), np.array([[4.0], [100.0]])]
    valid = [np.array([True]), np.array([True]), np.array([True, False])]
    res = sensitivity_indices(ref, variations, {'m': (0.0, 1.0)}, ['m'],
                              ['a', 'a', 'b'], medians={'m': 0.5}, valid=valid)
    assert res.si.loc['a', 'm'] == pytest.approx(1.0) and res.si.loc['b', 'm'] == 4.0
    assert res.gsi['m'] == pytest.approx(2.5)
    assert res.n_discarded == 1 and res.n_valid == 3
    assert res.counts.loc[('good', 'references'), 'm'] == 0


def test_bad_input():
    with pytest.raises(InputError):
        sensitivity_indices(np.zeros((2, 1)), [np.zeros((1, 1))], {'m': (0, 1)}, ['m'])
    with pytest.raises(InputError):
        sensitivity_indices(np.zeros((1, 1)), [np.zeros((1, 1))], {}, ['m'])
    with pytest.raises(InputError):
        sensitivity_indices(np.zeros((1, 1)), [np.zeros((1, 1))], {'m': (0, 1)}, ['m'],
                            form='std')


@dataclass
class ToyCandidate:
    id: str
    pose: Pose
    object_id: str = 'box'
    hand: str = 'toy'


def toy_metrics(pose):
    """Deterministic stand-in metrics of a hand pose: constant, x position, tilt angle."""
    tilt = Rotation.from_quat(pose.quaternion).magnitude()
    return {'flat': 0.5, 'x': float(pose.position[0]), 'tilt': float(tilt)}


def toy_close(obj, hand, candidate):
    """Stand-in closure: collision below z = -1.5 cm, no force closure beyond x = 2 cm."""
    p = candidate.pose.position
    if p[2] < -0.015:
        return SimpleNamespace(status='in_collision', metrics=None)
    return SimpleNamespace(status='ok', metrics=SimpleNamespace(
        raw=toy_metrics(candidate.pose), force_closure=bool(p[0] < 0.02)))


def test_run_sensitivity_with_a_stand_in_closure():
    refs = [ToyCandidate(f'r{j}', Pose(np.array([0.0, 0.0, 0.0]), np.array([0, 0, 0, 1.0]),
                                        'object')) for j in range(4)]
    refs.append(ToyCandidate('far', Pose(np.array([0.05, 0, 0]), np.array([0, 0, 0, 1.0]))))
    run = run_sensitivity('box', 'toy', refs, n=40, seed=3, close=toy_close, metric_names=NAMES,
                          progress=False)
    assert run.reference_ids == ['r0', 'r1', 'r2', 'r3']
    assert run.skipped_references['not_force_closure'] == 1
    # recount the discards from the same seeded variations
    expected = {'in_collision': 0, 'not_force_closure': 0}
    for j in range(4):
        poses, dist = perturb_pose(refs[j].pose, 40, seed=np.random.default_rng([3, j]))
        kept = [p for p in poses if p.position[2] >= -0.015 and p.position[0] < 0.02]
        expected['in_collision'] += sum(p.position[2] < -0.015 for p in poses)
        expected['not_force_closure'] += sum(p.position[2] >= -0.015 and p.position[0] >= 0.02
                                             for p in poses)
        assert np.allclose(run.variation_values[j][:, 1], [p.position[0] for p in kept])
        assert len(run.distances[j]) == len(kept)
    assert run.discarded['in_collision'] == expected['in_collision'] > 0
    assert run.discarded['not_force_closure'] == expected['not_force_closure']
    res = run.indices(RANGES)
    assert res.gsi_n['flat'] == pytest.approx(0.0)
    assert 5.0 < res.gsi_n['x'] < 15.0            # ~1 cm spread over a 10 cm range
    assert 20.0 < res.gsi_n['tilt'] < 50.0        # ~0.17 rad mean tilt over 0.5 rad
    assert res.n_variations == 160
    assert res.n_discarded == sum(run.discarded.values())
    assert res.n_valid == sum(len(v) for v in run.variation_values)
    per_hand = gsi_n_by_group(run, RANGES)
    assert list(per_hand.index) == ['toy']
    assert per_hand.loc['toy', 'x'] == pytest.approx(res.gsi_n['x'])
    distances, deltas, hands = run.changes()
    assert deltas.shape == (len(distances), 3) and set(hands) == {'toy'}
    both = SensitivityRun.concatenate([run, run])
    assert len(both.reference_ids) == 8 and both.discarded['in_collision'] == 2 * expected[
        'in_collision']


def test_run_sensitivity_needs_a_closure():
    with pytest.raises(InputError):
        run_sensitivity('box', 'toy', [], close=None)


def test_max_references_takes_the_first_that_hold():
    poses = [np.array([0.05, 0, 0]), np.zeros(3), np.array([0.03, 0, 0]), np.zeros(3),
             np.zeros(3)]
    refs = [ToyCandidate(f'r{j}', Pose(p, np.array([0, 0, 0, 1.0]))) for j, p in
            enumerate(poses)]
    run = run_sensitivity('box', 'toy', refs, n=5, seed=0, close=toy_close, metric_names=NAMES,
                          max_references=2, progress=False)
    assert run.reference_ids == ['r1', 'r3']
    assert run.skipped_references['not_force_closure'] == 2   # r0 and r2; r4 never tried
    assert run.n_generated.tolist() == [5, 5]
