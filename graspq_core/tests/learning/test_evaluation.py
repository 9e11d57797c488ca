import numpy as np
import pytest

from graspq_core.learning import evaluation
from graspq_core.learning.evaluation import ThresholdRule


def test_ece_zero_when_calibrated_and_known_value():
    p = np.repeat([0.05, 0.95], 20)
    y = np.concatenate([np.r_[1, np.zeros(19)], np.r_[np.ones(19), 0]])
    assert evaluation.expected_calibration_error(y, p) == pytest.approx(0.0, abs=1e-12)
    assert evaluation.expected_calibration_error([1, 1], [0.5, 0.5]) == pytest.approx(0.5)


def test_binary_scores():
    y = np.array([1, 1, 0, 0])
    s = evaluation.binary_scores(y, np.array([0.9, 0.6, 0.4, 0.7]))
    assert s['accuracy'] == 0.75 and s['precision'] == pytest.approx(2 / 3)
    assert s['recall'] == 1.0 and s['auc'] == 0.75 and s['null_error_rate'] == 0.5
    assert s['brier'] == pytest.approx(np.mean([0.01, 0.16, 0.16, 0.49]))
    assert np.isnan(evaluation.binary_scores(np.ones(3, int), np.ones(3))['auc'])


def test_threshold_rule_recovers_threshold_and_direction():
    x = np.linspace(0, 1, 101)
    rule = ThresholdRule('q').fit(x, (x <= 0.3).astype(int))
    assert rule.direction_ == -1 and rule.threshold_ == pytest.approx(0.305, abs=0.006)
    assert rule.train_accuracy_ == 1.0
    again = ThresholdRule.from_dict(rule.to_dict())
    assert np.array_equal(again.predict(x), rule.predict(x))
    # NaN values get the majority class
    assert rule.predict(np.array([np.nan]))[0] == 0


def test_single_metric_rules_and_physics(syn_table):
    rules = evaluation.fit_single_metric_rules(syn_table)
    assert set(rules) == set(('QA1', 'QA2', 'QA3', 'QB1', 'QB2', 'QB3', 'QC1', 'QC2', 'QD1',
                              'QD2'))
    best = evaluation.best_rule(rules)
    assert best in ('QA1', 'QA3', 'QD1')  # the synthetic rule weighs QA1 and QD1
    physics = evaluation.physics_baseline(syn_table)
    assert physics['accuracy'] > 0.8 and physics['coverage'] == 1.0
    assert evaluation.physics_baseline(syn_table.drop(columns='physics_success_rate')) is None


def test_compare_classifiers_rows(syn_table):
    rows = evaluation.compare_classifiers(syn_table, 'objects', classifiers=('tree', 'naive_bayes'),
                                          grid='small', n_splits=3)
    assert [r['classifier'] for r in rows] == ['tree', 'naive_bayes']
    for r in rows:
        assert 0 < r['cv_accuracy'] <= 1 and 0 < r['test']['accuracy'] <= 1
    three = evaluation.compare_classifiers(syn_table, 'objects', target='three',
                                           classifiers=('tree',), grid='none', n_splits=3)
    assert len(three[0]['test']['confusion']) == 3
