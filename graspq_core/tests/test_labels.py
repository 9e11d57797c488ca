import numpy as np
import pandas as pd
import pytest

from graspq_core.bags.sample import sample_try
from graspq_core.errors import InputError
from graspq_core.labels import (CLASSES, binary_labels, class_index, count_labels, group_labels,
                                label, majority, record_labels, summarize, table_labels)
from graspq_core.types import ExperimentalGrasp, Pose


def _table(groups_scores):
    rows = [{'group_id': g, 'cluster_id': f'{g}-{i % 2}', 'score': s}
            for g, scores in groups_scores.items() for i, s in enumerate(scores)]
    return pd.DataFrame(rows)


def test_binary_labels():
    assert binary_labels(['SUCCESS', 'FAIL', 'SUCCESS']).tolist() == [1, 0, 1]
    with pytest.raises(InputError, match='UNKNOWN'):
        binary_labels(['SUCCESS', 'UNKNOWN'])


def test_group_labels_definition():
    table = _table({'a': ['SUCCESS'] * 4, 'b': ['FAIL'] * 3, 'c': ['SUCCESS', 'FAIL', 'SUCCESS'],
                    'd': ['SUCCESS', 'UNKNOWN', 'SUCCESS']})
    labels = group_labels(table, 'group_id')
    assert labels.to_dict() == {'a': 'ROBUST', 'b': 'FUTILE', 'c': 'FRAGILE', 'd': 'ROBUST'}


def test_table_labels_per_try_and_cluster_level():
    table = _table({'c': ['SUCCESS', 'FAIL', 'SUCCESS', 'FAIL']})
    # group c disagrees -> every try FRAGILE; clusters c-0 (S, S) and c-1 (F, F) are homogeneous
    assert set(table_labels(table, 'group_id')) == {'FRAGILE'}
    assert table_labels(table, 'cluster_id').tolist() == ['ROBUST', 'FUTILE', 'ROBUST', 'FUTILE']


def test_unknown_tries_have_no_label():
    table = _table({'a': ['SUCCESS', 'UNKNOWN']})
    assert table_labels(table).tolist() == ['ROBUST', '']


def test_class_index():
    assert class_index(list(CLASSES)).tolist() == [0, 1, 2]
    with pytest.raises(InputError):
        class_index(['MAYBE'])
    assert np.array_equal(class_index([]), np.array([], dtype=int))


def _record(score, index=0, cluster='c1/o0/light', group='c1', qa1=0.5):
    return ExperimentalGrasp(
        try_id=f'{cluster}/t{index}', candidate_id=group, cluster_id=cluster, group_id=group,
        try_index=index, object_id='box', variant='light', hand='barrett', object_mass=0.1,
        object_volume=5e-4, orientation_id=0, gravity=np.array([0.0, 0.0, -1.0]),
        estimated_object_pose=Pose.identity(), true_object_pose=Pose.identity(),
        hand_pose=Pose.identity(), metrics={'QA1': qa1, 'QB1': np.nan}, score=score)


def test_labels():
    assert label(['SUCCESS', 'SUCCESS', 'UNKNOWN', 'SUCCESS']) == 'ROBUST'
    assert label(['FAIL', 'FAIL', 'FAIL']) == 'FUTILE'
    assert label(['SUCCESS', 'FAIL', 'SUCCESS', 'SUCCESS']) == 'FRAGILE'
    assert label(['UNKNOWN', 'UNKNOWN']) == ''
    assert majority(['SUCCESS', 'FAIL', 'SUCCESS']) == 'SUCCESS'
    assert majority(['SUCCESS', 'FAIL']) == 'FAIL'
    assert majority(['UNKNOWN']) == 'UNKNOWN'


def test_disagreeing_cluster_is_fragile_and_its_average_grasp_ignores_not_valid_tries():
    scores = ['SUCCESS', 'FAIL', 'UNKNOWN', 'SUCCESS', 'FAIL', 'SUCCESS']
    values = [0.2, 0.4, 9.0, 0.6, 0.8, 1.0]
    records = [_record(s, i, qa1=v) for i, (s, v) in enumerate(zip(scores, values))]
    summary = summarize(records)
    assert summary.label == 'FRAGILE'
    assert summary.score == 'SUCCESS'
    assert (summary.n_tries, summary.n_valid) == (6, 5)
    assert summary.metrics['QA1'] == pytest.approx(0.6)
    assert np.isnan(summary.metrics['QB1'])
    assert np.allclose(summary.gravity, [0, 0, -1])


def test_group_labels_span_variants_and_orientations():
    records = [_record('SUCCESS', 0, 'c1/o0/light', 'c1'),
               _record('SUCCESS', 1, 'c1/o0/light', 'c1'),
               _record('FAIL', 0, 'c1/o0/heavy', 'c1'), _record('FAIL', 0, 'c2/o1/light', 'c2'),
               _record('UNKNOWN', 0, 'c3/o0/light', 'c3')]
    assert record_labels(records, 'group_id') == {'c1': 'FRAGILE', 'c2': 'FUTILE', 'c3': ''}


def test_record_labels_follow_thesis_5_6():
    records = [sample_try(i) for i in range(6)]  # scores cycle SUCCESS, FAIL, UNKNOWN
    for r, cluster, score in zip(records, 'aabbcd', ['SUCCESS', 'SUCCESS', 'SUCCESS', 'FAIL',
                                                      'FAIL', 'UNKNOWN']):
        r.cluster_id, r.score = cluster, score
    assert record_labels(records) == {'a': 'ROBUST', 'b': 'FRAGILE', 'c': 'FUTILE', 'd': ''}
    assert count_labels(record_labels(records).values()) == {
        'ROBUST': 1, 'FRAGILE': 1, 'FUTILE': 1, 'UNLABELED': 1}
