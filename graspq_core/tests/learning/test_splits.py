import numpy as np
import pytest

from graspq_core.errors import InputError
from graspq_core.learning import splits


@pytest.mark.parametrize('how,column', [('objects', 'object_id'), ('clusters', 'cluster_id'),
                                        ('groups', 'group_id')])
def test_held_out_splits_share_no_group(syn_table, how, column):
    train, test = splits.train_test_indices(syn_table, how, seed=1)
    assert len(train) and len(test)
    assert len(np.intersect1d(train, test)) == 0
    assert len(train) + len(test) == len(syn_table)
    a = set(syn_table[column].iloc[train])
    b = set(syn_table[column].iloc[test])
    assert not a & b


def test_random_split_sizes(syn_table):
    train, test = splits.train_test_indices(syn_table, 'random', test_size=0.2, seed=0)
    assert abs(len(test) - 0.2 * len(syn_table)) <= 1


def test_hand_split(syn_table):
    train, test = splits.train_test_indices(syn_table, 'hand', test_hand='sdh')
    assert set(syn_table['hand'].iloc[test]) == {'sdh'}
    assert set(syn_table['hand'].iloc[train]) == {'barrett'}
    with pytest.raises(InputError, match='not in the table'):
        splits.train_test_indices(syn_table, 'hand', test_hand='shadow')
    one = syn_table[syn_table['hand'] == 'sdh']
    with pytest.raises(InputError, match='two hands'):
        splits.train_test_indices(one, 'hand')


def test_cv_folds_grouped(syn_table):
    folds = splits.cv_folds(syn_table, 'objects', n_splits=10)
    assert len(folds) == 6  # fewer objects than folds
    for tr, te in folds:
        assert not set(syn_table['object_id'].iloc[tr]) & set(syn_table['object_id'].iloc[te])
    covered = np.sort(np.concatenate([te for _, te in folds]))
    assert np.array_equal(covered, np.arange(len(syn_table)))


def test_split_errors(syn_table):
    with pytest.raises(InputError):
        splits.train_test_indices(syn_table, 'sideways')
    one_object = syn_table[syn_table['object_id'] == 'syn_obj_00']
    with pytest.raises(InputError, match='two distinct'):
        splits.train_test_indices(one_object, 'objects')
    assert splits.default_split('CS') == 'clusters' and splits.default_split('FS') == 'random'


def test_stratified_folds_partition_and_see_both_classes(syn_table):
    y = (syn_table['group_label'] == 'FRAGILE').to_numpy().astype(int)
    folds = splits.cv_folds(syn_table, 'groups', n_splits=5, y=y)
    covered = np.sort(np.concatenate([te for _, te in folds]))
    assert np.array_equal(covered, np.arange(len(syn_table)))
    for tr, te in folds:
        assert set(y[te]) == {0, 1}
        assert not set(syn_table['group_id'].iloc[tr]) & set(syn_table['group_id'].iloc[te])
