import numpy as np
import pytest

from graspq_core.errors import InputError
from graspq_core.learning import datasets
from graspq_core.constants import CLASSES
from graspq_core.learning.predictor import GraspSuccessPredictor


def test_shapes_and_probabilities(fitted_predictor, syn_table, syn_split):
    _, test = syn_split
    X = fitted_predictor.table_matrix(syn_table.iloc[test])
    n = len(test)
    for mode in ('two_step', 'direct'):
        proba = fitted_predictor.predict_proba(X, mode=mode)
        assert proba.shape == (n, 3)
        assert np.allclose(proba.sum(axis=1), 1.0)
        assert (proba >= 0).all() and (proba <= 1).all()
        labels = fitted_predictor.predict(X, mode=mode)
        assert labels.shape == (n,) and set(labels) <= set(CLASSES)
    p = fitted_predictor.predict_success_proba(X)
    assert p.shape == (n,) and ((p >= 0) & (p <= 1)).all()
    assert fitted_predictor.features_ == datasets.QM


def test_two_step_composition(fitted_predictor, syn_table):
    X = fitted_predictor.table_matrix(syn_table.iloc[:20])
    p1 = fitted_predictor.predict_fragile_proba(X)
    p2 = fitted_predictor.predict_robust_proba(X)
    proba = fitted_predictor.predict_proba(X)
    assert np.allclose(proba[:, 1], p1)
    assert np.allclose(proba[:, 0], (1 - p1) * p2)


def test_inputs_dict_array_dataframe(fitted_predictor, syn_table):
    row = syn_table.iloc[0]
    as_dict = {name: float(row[name]) for name in datasets.QM}
    as_array = np.array([as_dict[n] for n in datasets.QM])
    a = fitted_predictor.predict_proba(as_dict)
    b = fitted_predictor.predict_proba(as_array)
    c = fitted_predictor.predict_proba(syn_table.iloc[:1])
    d = fitted_predictor.predict_proba(syn_table.iloc[0])  # one row as a Series
    assert a.shape == (1, 3) and np.allclose(a, b) and np.allclose(a, c) and np.allclose(a, d)
    out = fitted_predictor.predict_grasps([as_dict, dict(as_dict, QD2=None)])
    assert out[0]['label'] in CLASSES
    assert sum(out[1]['probabilities'].values()) == pytest.approx(1.0)
    assert 0 <= out[0]['success_probability'] <= 1


def test_bad_inputs(fitted_predictor):
    with pytest.raises(InputError, match='missing the features QD2'):
        fitted_predictor.predict_proba({n: 0.1 for n in datasets.QM[:-1]})
    with pytest.raises(InputError, match=r'expected \(n, 7\)'):
        fitted_predictor.predict_proba(np.zeros((2, 5)))
    with pytest.raises(InputError):
        fitted_predictor.predict_proba([['a'] * 7])
    with pytest.raises(InputError, match='not fitted'):
        GraspSuccessPredictor().predict_proba(np.zeros((1, 7)))
    with pytest.raises(InputError):
        fitted_predictor.predict_proba(np.zeros((1, 7)), mode='three_step')


def test_held_out_objects_beat_chance(fitted_predictor, syn_table, syn_split):
    _, test = syn_split
    doc = fitted_predictor.score_table(syn_table.iloc[test])
    assert set(syn_table['object_id'].iloc[test]).isdisjoint(
        fitted_predictor.training_summary_['objects'])
    b = doc['binary']
    assert b['accuracy'] > 1 - b['null_error_rate']
    assert doc['robust_vs_futile']['accuracy'] > 0.8  # homogeneous grasps are separable here
    assert doc['best_single_metric']['name'] in fitted_predictor.single_metric_rules_
    assert set(doc) >= {'n', 'binary', 'three_class', 'fragile_filter', 'robust_vs_futile',
                        'best_single_metric'}


def test_candidate_source_and_context_signal(syn_table):
    sub = syn_table[syn_table['object_id'].isin(['syn_obj_00', 'syn_obj_01', 'syn_obj_02'])]
    p = GraspSuccessPredictor(classifier='naive_bayes', features='QMOG', source='candidate',
                              grid='none', n_splits=3).fit(sub)
    assert len(p.features_) == 12
    from_table = p.predict_proba(sub)  # a try table: reads the cand_* columns
    assert from_table.shape == (len(sub), 3)
    assert np.allclose(from_table, p.predict_proba(p.table_matrix(sub)))
    assert p.model_info_['binary']['classifier'] == 'naive_bayes'


def test_ranking_rows_feed_a_force_closure_model(syn_table):
    sub = syn_table[syn_table['object_id'].isin(['syn_obj_00', 'syn_obj_01', 'syn_obj_02'])]
    p = GraspSuccessPredictor(classifier='logreg', features='QFOG', source='candidate',
                              grid='none', n_splits=3).fit(sub)
    # what the ranking passes: the closure's raw metrics, force_closure and the context
    row = sub.iloc[0]
    grasp = {**{m: row[f'cand_{m}'] for m in datasets.METRIC_NAMES},
             'force_closure': bool(row['cand_QC1'] > 0),
             **{c: row[c] for c in datasets.OBJECT_FEATURES + datasets.GRAVITY_FEATURES}}
    assert np.allclose(p.predict_proba(grasp), p.predict_proba(sub.iloc[[0]]))


def test_auto_chooses_among_candidates(syn_table):
    sub = syn_table[syn_table['object_id'].isin(['syn_obj_00', 'syn_obj_01', 'syn_obj_02'])]
    p = GraspSuccessPredictor(classifier='auto', candidates=('naive_bayes', 'tree'), grid='small',
                              n_splits=3).fit(sub)
    assert {info['classifier'] for info in p.model_info_.values()} <= {'naive_bayes', 'tree'}


def test_auc_scoring_selects_by_the_order_of_the_predictions(syn_table):
    from graspq_core.learning import splits, zoo
    from graspq_core.learning.evaluation import target_labels
    table = datasets.prepare(
        syn_table[syn_table['object_id'].isin(['syn_obj_00', 'syn_obj_01', 'syn_obj_02'])])
    p = GraspSuccessPredictor(classifier='auto', candidates=('knn', 'tree'), grid='small',
                              n_splits=3, scoring='roc_auc', cv_split='objects').fit(table)
    # the binary model is the one of the two with the best grouped-CV AUC, searched as fit does
    y, keep = target_labels(table, 'binary', 'group_id')
    X = datasets.feature_matrix(table, p.features_, 'try')[keep]
    rows = table[keep].reset_index(drop=True)
    folds = splits.check_folds_have_classes(
        splits.cv_folds(rows, 'objects', 3, 0, y=y[keep]), y[keep])
    aucs = {name: zoo.tune(name, X, y[keep], folds, 'small', scoring='roc_auc')[1]['cv_score']
            for name in ('knn', 'tree')}
    info = p.model_info_['binary']
    assert info['cv_score'] == pytest.approx(max(aucs.values()))
    assert info['classifier'] == max(aucs, key=aucs.get)
    with pytest.raises(InputError, match='scoring'):
        GraspSuccessPredictor(scoring='f1').fit(table)


def test_single_class_task_falls_back_to_constant(syn_table):
    robust = syn_table[syn_table['group_label'] == 'ROBUST']
    p = GraspSuccessPredictor(classifier='tree', grid='none', n_splits=3).fit(robust)
    assert p.model_info_['fragile']['classifier'] == 'constant'
    assert np.allclose(p.predict_proba(robust)[:, 0], 1.0)


def test_bad_parameters(syn_table):
    with pytest.raises(InputError):
        GraspSuccessPredictor(classifier='forest').fit(syn_table)
    with pytest.raises(InputError):
        GraspSuccessPredictor(label_by='object_id').fit(syn_table)


def test_calibration_recorded(fitted_predictor):
    for task in ('binary', 'fragile', 'robust', 'three'):
        assert fitted_predictor.model_info_[task]['calibrated'] in ('out-of-fold', 'ensemble')
