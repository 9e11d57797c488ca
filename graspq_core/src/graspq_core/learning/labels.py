"""Labels of executed tries: binary success and Robust / Fragile / Futile over a group (thesis 5.6).

A group is a set of tries that share a candidate grasp (``group_id``: over weights and gravity
vectors, the thesis's 5.6 definition) or a candidate and one orientation and variant
(``cluster_id``: the 5.5 cluster). All-success is ROBUST, all-fail is FUTILE, any disagreement is
FRAGILE. UNKNOWN tries carry no outcome and do not take part.
"""

import numpy as np
import pandas as pd

from graspq_core.errors import InputError

SUCCESS, FAIL, UNKNOWN = 'SUCCESS', 'FAIL', 'UNKNOWN'
ROBUST, FRAGILE, FUTILE = 'ROBUST', 'FRAGILE', 'FUTILE'
#: order of the columns of every three-class probability array in graspq
CLASSES = (ROBUST, FRAGILE, FUTILE)


def binary_labels(scores):
    """Success labels of scored tries.

    Parameters
    ----------
    scores : (n,) str, each ``'SUCCESS'`` or ``'FAIL'``

    Returns
    -------
    y : (n,) int, 1 for SUCCESS, 0 for FAIL
    """
    scores = np.asarray(scores, dtype=object)
    bad = ~np.isin(scores, (SUCCESS, FAIL))
    if bad.any():
        raise InputError(f'score must be SUCCESS or FAIL, got {scores[bad][0]!r} '
                         '(drop UNKNOWN tries first)')
    return (scores == SUCCESS).astype(int)


def group_labels(table, by='group_id'):
    """Robust / Fragile / Futile label of every group of scored tries.

    Parameters
    ----------
    table : DataFrame with columns ``score`` and ``by``
    by : str, the grouping column (``'group_id'`` or ``'cluster_id'``)

    Returns
    -------
    labels : Series indexed by group id, values in :data:`CLASSES`
    """
    if by not in table.columns or 'score' not in table.columns:
        raise InputError(f'table needs the columns score and {by}')
    scored = table[table['score'].isin((SUCCESS, FAIL))]
    rate = (scored['score'] == SUCCESS).groupby(scored[by]).mean()
    labels = pd.Series(FRAGILE, index=rate.index, dtype=object)
    labels[rate == 1.0] = ROBUST
    labels[rate == 0.0] = FUTILE
    return labels


def rff_labels(table, by='group_id'):
    """Robust / Fragile / Futile label of every try, from the group it belongs to.

    Returns
    -------
    labels : (n,) object array aligned with ``table`` rows; ``''`` for UNKNOWN tries
    """
    per_group = group_labels(table, by)
    out = table[by].map(per_group).fillna('').to_numpy(dtype=object)
    out[~table['score'].isin((SUCCESS, FAIL)).to_numpy()] = ''
    return out


def class_index(labels):
    """(n,) int index into :data:`CLASSES` of each label; unknown labels raise InputError."""
    labels = np.asarray(labels, dtype=object)
    lookup = {c: i for i, c in enumerate(CLASSES)}
    try:
        return np.array([lookup[v] for v in labels], dtype=int)
    except KeyError as exc:
        raise InputError(f'label must be one of {", ".join(CLASSES)}, '
                         f'got {exc.args[0]!r}') from None
