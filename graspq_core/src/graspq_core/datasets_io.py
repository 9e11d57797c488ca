"""The try table ``tries.csv`` (docs/contracts.md, "Dataset tables"): one row per executed try.

:func:`try_row` builds a row from a :class:`graspq_core.types.ExperimentalGrasp`; the campaign,
``graspq bag export`` and the learning code share it so that every producer writes the same columns.
"""

import csv
import math
import os

from graspq_core.constants import CLASSES, CLOSURE_FEATURES, METRIC_NAMES
from graspq_core.errors import InputError
from graspq_core.files import atomic_write

#: what a ranking knows of a candidate beyond its metrics: force closure and the closure features
#: (:mod:`graspq_core.closure.features`); NaN in tables written before they were recorded
CANDIDATE_EXTRA = ('force_closure',) + CLOSURE_FEATURES
TRY_COLUMNS = (
    ('try_id', 'cluster_id', 'group_id', 'candidate_id', 'object_id', 'hand', 'variant',
     'object_mass', 'object_volume', 'orientation_id', 'gravity_x', 'gravity_y', 'gravity_z',
     'try_index', 'score', 'reason', 'last_step', 'lift_height', 'hold_time')
    + METRIC_NAMES + tuple(f'{n}_n' for n in METRIC_NAMES) + ('force_closure',)
    + tuple(f'cand_{n}' for n in METRIC_NAMES) + tuple(f'cand_{n}' for n in CANDIDATE_EXTRA)
    + ('cluster_label', 'group_label'))
#: columns an older try table may lack (read as NaN)
OPTIONAL_COLUMNS = frozenset(f'cand_{n}' for n in CANDIDATE_EXTRA)
_STR = {'try_id', 'cluster_id', 'group_id', 'candidate_id', 'object_id', 'hand', 'variant',
        'score', 'reason', 'last_step', 'cluster_label', 'group_label'}
_INT = {'orientation_id', 'try_index'}
_LABELS = ('',) + CLASSES


def try_row(record, candidate_metrics=None, cluster_label='', group_label=''):
    """One ``tries.csv`` row of a try.

    Parameters
    ----------
    record : types.ExperimentalGrasp
    candidate_metrics : dict name -> value or None, the candidate's (static closure) metrics,
        force closure and closure features for the ``cand_*`` columns (NaN when not given)
    cluster_label, group_label : '' or 'ROBUST' | 'FRAGILE' | 'FUTILE'

    Returns
    -------
    row : dict column -> value, the columns of :data:`TRY_COLUMNS` in order
    """
    for label in (cluster_label, group_label):
        if label not in _LABELS:
            raise InputError(f'label must be ROBUST, FRAGILE, FUTILE or empty, got {label!r}')
    g = [float(x) for x in record.gravity]
    if len(g) != 3:
        raise InputError(f'try {record.try_id}: gravity must have 3 components')
    row = {'try_id': record.try_id, 'cluster_id': record.cluster_id, 'group_id': record.group_id,
           'candidate_id': record.candidate_id, 'object_id': record.object_id,
           'hand': record.hand, 'variant': record.variant,
           'object_mass': float(record.object_mass), 'object_volume': float(record.object_volume),
           'orientation_id': int(record.orientation_id),
           'gravity_x': g[0], 'gravity_y': g[1], 'gravity_z': g[2],
           'try_index': int(record.try_index), 'score': record.score, 'reason': record.reason,
           'last_step': record.last_step, 'lift_height': float(record.lift_height),
           'hold_time': float(record.hold_time)}
    candidate_metrics = candidate_metrics or {}
    for n in METRIC_NAMES:
        row[n] = float(record.metrics.get(n, math.nan))
    for n in METRIC_NAMES:
        row[f'{n}_n'] = float(record.metrics_normalized.get(n, math.nan))
    row['force_closure'] = bool(record.force_closure)
    for n in METRIC_NAMES + CANDIDATE_EXTRA:
        row[f'cand_{n}'] = float(candidate_metrics.get(n, math.nan))
    row['cluster_label'] = cluster_label
    row['group_label'] = group_label
    return row


def write_tries_csv(rows, path):
    """Write try rows to a CSV (atomically: temporary file, then rename).

    Columns are :data:`TRY_COLUMNS` followed by any extra keys of the first row; NaN is written
    as an empty cell, booleans as ``True``/``False``.

    Returns
    -------
    path : str
    """
    rows = list(rows)
    extra = [k for k in (rows[0] if rows else {}) if k not in TRY_COLUMNS]
    columns = list(TRY_COLUMNS) + extra
    path = os.fspath(path)
    with atomic_write(path, 'w', newline='', encoding='utf-8') as f:
        writer = csv.DictWriter(f, fieldnames=columns, extrasaction='raise')
        writer.writeheader()
        for row in rows:
            missing = [c for c in TRY_COLUMNS if c not in row and c not in OPTIONAL_COLUMNS]
            if missing:
                raise InputError(f'try row lacks column(s) {", ".join(missing)}')
            writer.writerow({k: _cell(row.get(k, '')) for k in columns})
    return path


def read_tries_csv(path):
    """Read a ``tries.csv`` back into typed rows.

    Returns
    -------
    rows : list of dict, column -> str / int / float (NaN for empty) / bool (``force_closure``)
    """
    if not os.path.isfile(path):
        raise InputError(f'{path}: no such try table')
    with open(path, newline='', encoding='utf-8') as f:
        reader = csv.DictReader(f)
        missing = [c for c in TRY_COLUMNS if c not in (reader.fieldnames or ())
                   and c not in OPTIONAL_COLUMNS]
        if missing:
            raise InputError(f'{path}: missing column(s) {", ".join(missing[:5])}')
        absent = dict.fromkeys((c for c in OPTIONAL_COLUMNS
                                if c not in (reader.fieldnames or ())), math.nan)
        return [{**{k: _parse(k, v) for k, v in row.items()}, **absent} for row in reader]


def _cell(value):
    if isinstance(value, float) and math.isnan(value):
        return ''
    return value


def _parse(column, text):
    if column in _STR:
        return text
    if column == 'force_closure':
        return text.strip().lower() in ('true', '1')
    if column in _INT:
        return int(text)
    try:
        return float(text) if text != '' else math.nan
    except ValueError:
        return text

