"""Train / test splits and cross-validation folds of try tables.

``how`` names what the test split holds out:

- ``'random'``: tries at random (the thesis's FS, SS, GS, OGS).
- ``'clusters'``: whole clusters (``cluster_id``, thesis CS).
- ``'groups'``: whole candidates (``group_id``), so no candidate is on both sides.
- ``'objects'``: whole objects (``object_id``): no object is in both train and test.
- ``'hand'``: one hand (``test_hand``, default the hand with the fewest tries) is the test split.

Cross-validation on a training split groups by the same column, so that the hyper-parameter search
measures the same kind of generalisation as the final test.
"""

import numpy as np
from sklearn.model_selection import (GroupKFold, GroupShuffleSplit, KFold, ShuffleSplit,
                                     StratifiedGroupKFold, StratifiedKFold)

from graspq_core.errors import InputError

SPLITS = ('random', 'clusters', 'groups', 'objects', 'hand')
_GROUP_COLUMN = {'random': None, 'clusters': 'cluster_id', 'groups': 'group_id',
                 'objects': 'object_id', 'hand': 'hand'}
_DEFAULT = {'FS': 'random', 'CS': 'clusters', 'SS': 'random', 'GS': 'random', 'OGS': 'random'}


def default_split(view_name):
    """The split the thesis uses for a dataset view (5.5.2): CS held-out clusters, others random."""
    return _DEFAULT[view_name]


def group_column(how):
    """Column whose values a split keeps on one side, or None for ``'random'``."""
    if how not in _GROUP_COLUMN:
        raise InputError(f'unknown split {how!r}; choose from {", ".join(SPLITS)}')
    return _GROUP_COLUMN[how]


def train_test_indices(table, how='objects', test_size=0.2, seed=0, test_hand=None):
    """Row indices of a train / test split.

    Parameters
    ----------
    table : DataFrame of tries
    how : one of :data:`SPLITS`
    test_size : float in (0, 1), share of rows (random) or of groups held out
    seed : int
    test_hand : str or None, the held-out hand for ``how='hand'``

    Returns
    -------
    train, test : (n_train,) int, (n_test,) int, positional indices, disjoint, both non-empty
    """
    n = len(table)
    if not 0 < test_size < 1:
        raise InputError(f'test_size must be in (0, 1), got {test_size}')
    column = group_column(how)
    if how == 'hand':
        hands = table['hand'].to_numpy(dtype=object)
        names, counts = np.unique(hands, return_counts=True)
        if len(names) < 2:
            raise InputError('a held-out-hand split needs tries of at least two hands')
        if test_hand is None:
            test_hand = names[np.argmin(counts)]
        if test_hand not in names:
            raise InputError(f'hand {test_hand!r} is not in the table ({", ".join(names)})')
        test = np.flatnonzero(hands == test_hand)
        train = np.flatnonzero(hands != test_hand)
        return train, test
    if column is None:
        if n < 2:
            raise InputError('a split needs at least two tries')
        splitter = ShuffleSplit(n_splits=1, test_size=test_size, random_state=seed)
        train, test = next(splitter.split(np.zeros(n)))
        return np.sort(train), np.sort(test)
    groups = table[column].to_numpy(dtype=object)
    if len(np.unique(groups)) < 2:
        raise InputError(f'a held-out {how} split needs at least two distinct {column} values')
    splitter = GroupShuffleSplit(n_splits=1, test_size=test_size, random_state=seed)
    train, test = next(splitter.split(np.zeros(n), groups=groups))
    return np.sort(train), np.sort(test)


def cv_folds(table, how='objects', n_splits=10, seed=0, y=None):
    """Cross-validation folds over a (training) table, grouped like ``how``.

    ``'hand'`` folds group by object (one hand is already all of the training data). The number of
    folds is reduced to the number of groups when there are fewer. With labels ``y`` the folds are
    also stratified (``StratifiedGroupKFold``), so that each fold sees every class when possible.
    The folds always partition the rows.

    Returns
    -------
    folds : list of (train, test) pairs of positional index arrays
    """
    n = len(table)
    column = 'object_id' if how == 'hand' else group_column(how)
    if column is None:
        k = max(2, min(n_splits, n))
        if y is not None and np.unique(y, return_counts=True)[1].min() >= k:
            splitter = StratifiedKFold(n_splits=k, shuffle=True, random_state=seed)
            return list(splitter.split(np.zeros(n), y))
        return list(KFold(n_splits=k, shuffle=True, random_state=seed).split(np.zeros(n)))
    groups = table[column].to_numpy(dtype=object)
    n_groups = len(np.unique(groups))
    if n_groups < 2:
        # nothing to hold out by group: fall back to grouping by candidate
        groups = table['group_id'].to_numpy(dtype=object)
        n_groups = len(np.unique(groups))
        if n_groups < 2:
            raise InputError('cross-validation needs at least two candidates')
    k = max(2, min(n_splits, n_groups))
    if y is not None:
        splitter = StratifiedGroupKFold(n_splits=k, shuffle=True, random_state=seed)
        return list(splitter.split(np.zeros(n), y, groups=groups))
    splitter = GroupKFold(n_splits=k, shuffle=True, random_state=seed)
    return list(splitter.split(np.zeros(n), groups=groups))


def check_folds_have_classes(folds, y):
    """Keep only folds whose training side has every class of ``y`` (small data can lack one)."""
    classes = np.unique(y)
    return [(tr, te) for tr, te in folds if len(np.unique(y[tr])) == len(classes)]
