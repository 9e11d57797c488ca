"""Try tables as learning data: loading, the thesis's dataset views and input signals (5.5.2).

Views (all drop UNKNOWN tries, which carry no outcome, thesis footnote 2):

- **FS** experimental grasps (every scored try); split randomly.
- **CS** the same grasps, split by held-out cluster (:mod:`graspq_core.learning.splits`).
- **SS** average grasps: one row per cluster, mean metrics, majority score (ties -> FAIL).
- **GS** tries of candidates that were tried under more than one gravity vector.
- **OGS** one table per gravity vector, named like the thesis (``OGS-Z`` for (0, 0, -1)).

Signals: QM (the seven independent metrics), QMO (+ object volume, mass), QMG (+ gravity vector),
QMOG (all twelve); QFOG (all ten metrics, force closure, object and gravity: sixteen; QC1 and
force closure are what the thesis ranks by, and both are known before execution). Metrics may be
NaN (undefined for a grasp); the classifiers impute them inside
their pipelines (median of the training data, :mod:`graspq_core.learning.zoo`), so a table with NaN
metrics is valid input.
"""

import os

import numpy as np
import pandas as pd

from graspq_core.errors import InputError
from graspq_core import labels
from graspq_core.constants import (CLOSURE_FEATURES, FAIL, INDEPENDENT_METRICS, METRIC_NAMES,
                                   SUCCESS)

QM = INDEPENDENT_METRICS
OBJECT_FEATURES = ('object_volume', 'object_mass')
GRAVITY_FEATURES = ('gravity_x', 'gravity_y', 'gravity_z')
SIGNALS = {
    'QM': QM,
    'QMO': QM + OBJECT_FEATURES,
    'QMG': QM + GRAVITY_FEATURES,
    'QMOG': QM + OBJECT_FEATURES + GRAVITY_FEATURES,
    'QFOG': METRIC_NAMES + ('force_closure',) + OBJECT_FEATURES + GRAVITY_FEATURES,
    # + what the closure tells beyond the metrics (graspq_core.closure.features)
    'QFOGC': METRIC_NAMES + ('force_closure',) + OBJECT_FEATURES + GRAVITY_FEATURES
    + CLOSURE_FEATURES,
}
ID_COLUMNS = ('try_id', 'cluster_id', 'group_id', 'candidate_id', 'object_id', 'hand')
REQUIRED = ID_COLUMNS + ('score',) + OBJECT_FEATURES + GRAVITY_FEATURES + QM
VIEWS = ('FS', 'CS', 'SS', 'GS', 'OGS')
#: the features a try table keeps of the candidate (``cand_<name>``), besides its metrics
CANDIDATE = ('force_closure',) + CLOSURE_FEATURES


def _check(table, where):
    missing = [c for c in REQUIRED if c not in table.columns]
    if missing:
        raise InputError(f'{where}: missing columns {", ".join(missing)}')


def load_tries(paths, keep_unknown=False):
    """Read one or more try tables.

    Parameters
    ----------
    paths : str or sequence of str, dataset directories holding ``tries.csv`` (or
      ``tries.csv.gz``) or CSV files (``.csv.gz`` too)
    keep_unknown : bool, keep UNKNOWN tries (default: drop them)

    Returns
    -------
    table : DataFrame, one row per try; a ``dataset`` column says which path each row came from
      and ``synthetic`` is True for rows of a directory with a ``SYNTHETIC`` marker. When several
      paths are given, ids are prefixed ``<k>:`` so that groups never merge across datasets.
    """
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    if not paths:
        raise InputError('no dataset given')
    tables = []
    for k, path in enumerate(paths):
        path = os.fspath(path)
        csv = path
        if os.path.isdir(path):   # a committed dataset may be compressed
            csv = next((os.path.join(path, name) for name in ('tries.csv', 'tries.csv.gz')
                        if os.path.isfile(os.path.join(path, name))), '')
        if not os.path.isfile(csv):
            raise InputError(f'{path}: no tries.csv (or tries.csv.gz) found')
        try:
            table = pd.read_csv(csv, dtype={c: str for c in ID_COLUMNS + ('score',)},
                                keep_default_na=False, na_values=['', 'nan', 'NaN'])
        except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
            raise InputError(f'{csv}: not a readable CSV ({str(exc).splitlines()[0]})') from None
        _check(table, csv)
        for c in ID_COLUMNS + ('score',):
            table[c] = table[c].fillna('').astype(str)
        bad = ~table['score'].isin((SUCCESS, FAIL, 'UNKNOWN'))
        if bad.any():
            raise InputError(f'{csv}: score must be SUCCESS, FAIL or UNKNOWN, '
                             f'got {table["score"][bad].iloc[0]!r}')
        table['dataset'] = path
        marker_dir = path if os.path.isdir(path) else os.path.dirname(csv)
        table['synthetic'] = os.path.exists(os.path.join(marker_dir, 'SYNTHETIC'))
        if len(paths) > 1:
            for c in ('try_id', 'cluster_id', 'group_id', 'candidate_id'):
                table[c] = f'{k}:' + table[c]
        tables.append(table)
    table = pd.concat(tables, ignore_index=True)
    return prepare(table, keep_unknown=keep_unknown)


def prepare(table, keep_unknown=False):
    """Validate an in-memory try table, drop UNKNOWN tries and (re)compute the labels.

    ``cluster_label`` (over ``cluster_id``) and ``group_label`` (over ``group_id``) are recomputed
    from the scored tries that remain, so that filtering a table never leaves stale labels.
    """
    _check(table, 'try table')
    table = table.copy()
    if not keep_unknown:
        table = table[table['score'].isin((SUCCESS, FAIL))].reset_index(drop=True)
    if len(table) == 0:
        raise InputError('try table has no SUCCESS or FAIL tries')
    for c in REQUIRED[len(ID_COLUMNS) + 1:]:
        table[c] = pd.to_numeric(table[c], errors='coerce').astype(float)
    table['cluster_label'] = labels.table_labels(table, 'cluster_id')
    table['group_label'] = labels.table_labels(table, 'group_id')
    return table


def feature_names(signal='QM'):
    """Column names of an input signal (``'QM'``, ``'QMO'``, ``'QMG'``, ``'QMOG'``) or a tuple."""
    if isinstance(signal, str):
        if signal not in SIGNALS:
            raise InputError(f'unknown signal {signal!r}; choose from {", ".join(SIGNALS)}')
        return SIGNALS[signal]
    return tuple(signal)


def feature_matrix(table, features='QM', source='try'):
    """Input matrix of a table.

    Parameters
    ----------
    table : DataFrame of tries (or average grasps)
    features : signal name or sequence of column names
    source : ``'try'`` (metrics re-evaluated on the executed grasp, the thesis's experimental
      grasp) or ``'candidate'`` (the candidate's metrics, ``cand_<name>`` columns; what is known
      before execution); the closure features are read from the candidate either way

    Returns
    -------
    X : (n, d) float, NaN where a value is undefined
    """
    names = feature_names(features)
    if source not in ('try', 'candidate'):
        raise InputError(f"source must be 'try' or 'candidate', got {source!r}")
    columns = []
    table = with_candidate_force_closure(table)
    for name in names:
        # the closure features are the candidate's only (an executed grasp's are not recorded)
        candidate = (source == 'candidate' and (name in METRIC_NAMES or name in CANDIDATE)) \
            or name in CLOSURE_FEATURES
        column = f'cand_{name}' if candidate else name
        if column not in table.columns:
            raise InputError(f'try table has no column {column}')
        columns.append(column)
    return table[columns].apply(pd.to_numeric, errors='coerce').to_numpy(dtype=float)


def with_candidate_force_closure(table):
    """``table`` with a ``cand_force_closure`` column (1.0 / 0.0; NaN where the candidate's QC1
    is undefined) derived from ``cand_QC1`` when it has none: QC1 > 0 exactly when the origin is
    strictly inside the wrench hull (:func:`graspq_core.metrics.wrench_space.wrench_hull`)."""
    if 'cand_QC1' not in table.columns:
        return table
    qc1 = pd.to_numeric(table['cand_QC1'], errors='coerce')
    derived = (qc1 > 0).astype(float).where(qc1.notna())
    if 'cand_force_closure' in table.columns:   # recorded where known (older tables: NaN)
        recorded = pd.to_numeric(table['cand_force_closure'], errors='coerce')
        if recorded.notna().all():
            return table
        derived = recorded.where(recorded.notna(), derived)
    return table.assign(cand_force_closure=derived)


def average_grasps(table):
    """SS view: one row per cluster with mean numeric columns and the majority score
    (:func:`graspq_core.labels.average_grasps`; ties score FAIL).

    Returns
    -------
    ss : DataFrame, one row per ``cluster_id``; ``n_tries`` counts its tries
    """
    return labels.average_grasps(prepare(table), id_columns=ID_COLUMNS)


def _gravity_keys(table, decimals=3):
    g = table[list(GRAVITY_FEATURES)].to_numpy(float).round(decimals)
    return [tuple(v) for v in g]


def gravity_name(g, tol=0.1):
    """Thesis-style name of a gravity vector: ``(0, 0, -1)`` -> ``'OGS-Z'``, ``(1, -1, 0)`` ->
    ``'OGSX-Y'`` (components smaller than ``tol`` times the norm are ignored)."""
    g = np.asarray(g, dtype=float)
    norm = np.linalg.norm(g)
    if not np.isfinite(norm) or norm == 0:
        return 'OGS?'
    parts = [('-' if v < 0 else '') + axis for v, axis in zip(g, 'XYZ') if abs(v) > tol * norm]
    return 'OGS' + ''.join(parts)


def gravity_set(table):
    """GS view: tries whose candidate was tried under more than one gravity vector."""
    table = prepare(table)
    keys = pd.Series(_gravity_keys(table), index=table.index)
    n_gravity = keys.groupby(table['candidate_id']).nunique()
    keep = table['candidate_id'].map(n_gravity) > 1
    return table[keep].reset_index(drop=True)


def one_gravity_sets(table):
    """OGS views: dict thesis name (``'OGS-Z'`` ...) -> tries under that gravity vector."""
    table = prepare(table)
    keys = _gravity_keys(table)
    out = {}
    for key in sorted(set(keys)):
        mask = np.array([k == key for k in keys])
        name = gravity_name(key)
        if name in out:  # two vectors with the same axis signature
            name = f'{name}{key}'
        out[name] = table[mask].reset_index(drop=True)
    return out


def view(table, name):
    """A dataset view by name: ``'FS'``, ``'CS'``, ``'SS'``, ``'GS'`` (DataFrames) or ``'OGS'``
    (dict of DataFrames). FS and CS hold the same rows; they differ in how they are split
    (:func:`graspq_core.learning.splits.default_split`)."""
    if name in ('FS', 'CS'):
        return prepare(table)
    if name == 'SS':
        return average_grasps(table)
    if name == 'GS':
        return gravity_set(table)
    if name == 'OGS':
        return one_gravity_sets(table)
    raise InputError(f'unknown dataset view {name!r}; choose from {", ".join(VIEWS)}')


def summary(table):
    """Counts of a try table: dict with n, successes, objects, hands, clusters, groups and the
    Robust / Fragile / Futile share of groups."""
    table = prepare(table)
    groups = table.groupby('group_id')['group_label'].first()
    return {
        'n': int(len(table)),
        'n_success': int((table['score'] == SUCCESS).sum()),
        'objects': sorted(table['object_id'].unique().tolist()),
        'hands': sorted(table['hand'].unique().tolist()),
        'n_clusters': int(table['cluster_id'].nunique()),
        'n_groups': int(len(groups)),
        'group_labels': {k: int(v) for k, v in groups.value_counts().items()},
        'synthetic': bool(table['synthetic'].any()) if 'synthetic' in table.columns else False,
    }
