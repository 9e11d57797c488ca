import numpy as np
import pandas as pd
import pytest

from graspq_core.errors import InputError
from graspq_core.learning.labels import (CLASSES, binary_labels, class_index, group_labels,
                                         rff_labels)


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


def test_rff_labels_per_try_and_cluster_level():
    table = _table({'c': ['SUCCESS', 'FAIL', 'SUCCESS', 'FAIL']})
    # group c disagrees -> every try FRAGILE; clusters c-0 (S, S) and c-1 (F, F) are homogeneous
    assert set(rff_labels(table, 'group_id')) == {'FRAGILE'}
    assert rff_labels(table, 'cluster_id').tolist() == ['ROBUST', 'FUTILE', 'ROBUST', 'FUTILE']


def test_unknown_tries_have_no_label():
    table = _table({'a': ['SUCCESS', 'UNKNOWN']})
    assert rff_labels(table).tolist() == ['ROBUST', '']


def test_class_index():
    assert class_index(list(CLASSES)).tolist() == [0, 1, 2]
    with pytest.raises(InputError):
        class_index(['MAYBE'])
    assert np.array_equal(class_index([]), np.array([], dtype=int))
