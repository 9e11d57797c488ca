"""``graspq bench ranking``'s scoring: every ordering scored on the same executed tries."""

import pytest

ranking = pytest.importorskip('graspq_bench.ranking')


def test_orderings_are_scored_on_the_same_tries():
    # four reachable candidates in the model's order, with their executed success rates
    grasps = [{'p_success': 0.9, 'QC1': 0.00, 'mean_normalised': 0.2, 'physics': 0.1,
               'success': 0.2},
              {'p_success': 0.8, 'QC1': 0.05, 'mean_normalised': 0.9, 'physics': 0.9,
               'success': 1.0},
              {'p_success': 0.7, 'QC1': 0.10, 'mean_normalised': 0.1, 'physics': float('nan'),
               'success': 0.6},
              {'p_success': 0.1, 'QC1': 0.01, 'mean_normalised': 0.5, 'physics': 0.5,
               'success': 0.0}]
    s = ranking.score_case({'grasps': grasps})
    assert s['model'][0] == 0.2 and s['QC1'][0] == 0.6 and s['mean_normalised'][0] == 1.0
    assert s['physics'][0] == 1.0          # a candidate without a physics rate goes last
    assert s['ceiling'] == (1.0, pytest.approx(0.45))
    assert s['random'] == (pytest.approx(0.45), pytest.approx(0.45))
    assert s['model'][1] == pytest.approx(0.45)   # fewer than five: the mean over all
    assert ranking.score_case({'grasps': []}) == {}


def test_a_compared_model_is_scored_by_its_own_order():
    grasps = [{'p_success': 0.9, 'model:other': 0.1, 'QC1': 0.0, 'mean_normalised': 0.0,
               'physics': 0.0, 'success': 0.0},
              {'p_success': 0.5, 'model:other': 0.8, 'QC1': 0.0, 'mean_normalised': 0.0,
               'physics': 0.0, 'success': 1.0}]
    s = ranking.score_case({'grasps': grasps})
    assert s['model'][0] == 0.0 and s['model:other'][0] == 1.0
