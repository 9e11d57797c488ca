"""Labels of executed tries, in one place: success, Robust / Fragile / Futile, majority, averages.

A set of tries is labelled by its scored tries only (UNKNOWN = Not valid carries no outcome,
thesis 5.5.2): all SUCCESS is ROBUST, all FAIL is FUTILE, both is FRAGILE (thesis 5.6); a set
with no scored try has no label (``''``, UNLABELED in messages). The sets are clusters (one
candidate under one gravity vector and weight, :func:`graspq_core.constants.cluster_id`) or
groups (every try of one candidate). An *average grasp* (thesis 5.5.1) is a cluster's mean metrics
with its majority score; a tie, possible only when a cluster ran out of attempts, is FAIL: the
grasp did not hold reliably.

Functions take plain score sequences, records (anything with ``.score`` and the key attribute) or
pandas tables (columns ``score`` and the key), so execution, learning, the try tables, relabelling
and the nodes all label the same way.
"""

from collections import Counter
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from graspq_core.constants import (CLASSES, FAIL, FRAGILE, FUTILE, ROBUST, SUCCESS, UNKNOWN,
                                   UNLABELED, VALID_SCORES)
from graspq_core.errors import InputError

__all__ = ['CLASSES', 'ROBUST', 'FRAGILE', 'FUTILE', 'SUCCESS', 'FAIL', 'UNKNOWN',
           'label', 'majority', 'binary_labels', 'labels_by', 'record_labels', 'table_labels',
           'group_labels', 'class_index', 'count_labels', 'ClusterSummary', 'summarize',
           'average_grasps']


def label(scores):
    """Robust / Fragile / Futile of a set of try scores; UNKNOWN tries are ignored.

    Parameters
    ----------
    scores : iterable of str, 'SUCCESS' | 'FAIL' | 'UNKNOWN'

    Returns
    -------
    'ROBUST' (all SUCCESS), 'FUTILE' (all FAIL), 'FRAGILE' (both) or '' (no valid try)
    """
    valid = {s for s in scores if s in VALID_SCORES}
    if not valid:
        return ''
    if valid == {SUCCESS}:
        return ROBUST
    if valid == {FAIL}:
        return FUTILE
    return FRAGILE


def majority(scores):
    """Most frequent valid score; a tie counts as FAIL; UNKNOWN when there is no valid try."""
    counts = Counter(s for s in scores if s in VALID_SCORES)
    if not counts:
        return UNKNOWN
    return SUCCESS if counts[SUCCESS] > counts[FAIL] else FAIL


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
    bad = ~np.isin(scores, VALID_SCORES)
    if bad.any():
        raise InputError(f'score must be SUCCESS or FAIL, got {scores[bad][0]!r} '
                         '(drop UNKNOWN tries first)')
    return (scores == SUCCESS).astype(int)


def labels_by(keys, scores):
    """The label of every set of tries sharing a key.

    Parameters
    ----------
    keys : iterable of hashable, one per try (cluster or group ids)
    scores : iterable of str, one per try

    Returns
    -------
    dict key -> label ('' for a set without a valid try)
    """
    by_key: dict[Any, list[str]] = {}
    for key, score in zip(keys, scores):
        by_key.setdefault(key, []).append(score)
    return {key: label(values) for key, values in by_key.items()}


def record_labels(records, key='cluster_id'):
    """dict key value -> label of the records (``.score`` and ``key`` attributes) sharing it."""
    records = list(records)
    return labels_by((getattr(r, key) for r in records), (r.score for r in records))


def group_labels(table, by='group_id'):
    """Robust / Fragile / Futile label of every set of scored tries of a table.

    Parameters
    ----------
    table : DataFrame with columns ``score`` and ``by``
    by : str, the grouping column (``'group_id'`` or ``'cluster_id'``)

    Returns
    -------
    labels : Series indexed by set id, values in :data:`CLASSES` (sets without a scored try are
        left out)
    """
    if by not in table.columns or 'score' not in table.columns:
        raise InputError(f'table needs the columns score and {by}')
    scored = table[table['score'].isin(VALID_SCORES)]
    rate = (scored['score'] == SUCCESS).groupby(scored[by]).mean()
    labels = pd.Series(FRAGILE, index=rate.index, dtype=object)
    labels[rate == 1.0] = ROBUST
    labels[rate == 0.0] = FUTILE
    return labels


def table_labels(table, by='group_id'):
    """Robust / Fragile / Futile label of every try of a table, from the set it belongs to.

    Returns
    -------
    labels : (n,) object array aligned with ``table`` rows; ``''`` for UNKNOWN tries (they carry
        no outcome of their own)
    """
    per_set = group_labels(table, by)
    out = table[by].map(per_set).fillna('').to_numpy(dtype=object)
    out[~table['score'].isin(VALID_SCORES).to_numpy()] = ''
    return out


def count_labels(values):
    """dict label -> how many of ``values`` carry it; '' counts as UNLABELED."""
    return dict(Counter(value or UNLABELED for value in values))


def class_index(labels):
    """(n,) int index into :data:`CLASSES` of each label; unknown labels raise InputError."""
    labels = np.asarray(labels, dtype=object)
    lookup = {c: i for i, c in enumerate(CLASSES)}
    try:
        return np.array([lookup[v] for v in labels], dtype=int)
    except KeyError as exc:
        raise InputError(f'label must be one of {", ".join(CLASSES)}, '
                         f'got {exc.args[0]!r}') from None


@dataclass
class ClusterSummary:
    """A cluster's average grasp (thesis 5.5.1): mean metrics and majority score of its tries.

    cluster_id, group_id, candidate_id : str
    n_tries, n_valid : int
    scores : list of str, in try order
    score : majority score; label : cluster label
    metrics : dict name -> mean over valid tries (NaN-aware; NaN when none)
    gravity : (3,) float, mean gravity vector of the tries (object frame)
    """

    cluster_id: str
    group_id: str
    candidate_id: str
    n_tries: int
    n_valid: int
    scores: list
    score: str
    label: str
    metrics: dict = field(default_factory=dict)
    gravity: np.ndarray | None = None


def summarize(records):
    """The :class:`ClusterSummary` of one cluster's :class:`~graspq_core.types.ExperimentalGrasp`
    records."""
    if not records:
        raise InputError('a cluster needs at least one try')
    first = records[0]
    scores = [r.score for r in records]
    valid = [r for r in records if r.score in VALID_SCORES]
    names = sorted({name for r in records for name in r.metrics})
    metrics = {}
    for name in names:
        values = np.array([r.metrics.get(name, np.nan) for r in valid], dtype=float)
        finite = values[np.isfinite(values)]
        metrics[name] = float(finite.mean()) if len(finite) else float('nan')
    gravity = np.mean([np.asarray(r.gravity, float) for r in records], axis=0)
    return ClusterSummary(first.cluster_id, first.group_id, first.candidate_id, len(records),
                          len(valid), scores, majority(scores), label(scores), metrics, gravity)


def average_grasps(table, id_columns=()):
    """Average grasps of a table of scored tries: one row per ``cluster_id``.

    Numeric columns are averaged (NaN-aware); the others keep their first value; ``score`` is the
    majority (ties FAIL); ``n_tries`` counts the tries; ``try_id`` becomes the cluster id; the
    labels are those of the cluster's tries.

    Parameters
    ----------
    table : DataFrame of SUCCESS / FAIL tries with ``cluster_id``, ``score``, ``cluster_label``,
        ``group_label``
    id_columns : sequence of str, columns never averaged even when numeric

    Returns
    -------
    DataFrame, one row per cluster
    """
    numeric = [c for c in table.columns if c not in id_columns and c != 'cluster_id'
               and pd.api.types.is_numeric_dtype(table[c]) and table[c].dtype != bool]
    grouped = table.groupby('cluster_id', sort=False)
    means = grouped[numeric].mean()
    first = grouped[[c for c in table.columns if c not in numeric and c != 'cluster_id']].first()
    success_rate = (table['score'] == SUCCESS).groupby(table['cluster_id'], sort=False).mean()
    out = first.join(means)
    out['score'] = np.where(success_rate > 0.5, SUCCESS, FAIL)
    out['n_tries'] = grouped.size()
    out = out.reset_index()
    out['try_id'] = out['cluster_id']
    for column in ('cluster_label', 'group_label'):
        out[column] = out['cluster_id'].map(table.groupby('cluster_id')[column].first())
    return out
