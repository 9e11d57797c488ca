"""Reading metric tables (``candidates.csv``, ``tries.csv``, ...) for the analyses.

The analyses need one row per evaluated grasp with the ten raw metric columns ``QA1..QD2`` and,
when present, the ``hand`` and ``object_id`` columns (docs/contracts.md, dataset tables).
"""

from pathlib import Path

import numpy as np
import pandas as pd

from graspq_core.constants import METRIC_NAMES
from graspq_core.errors import InputError

#: Columns carried along with the metrics when a table has them.
ID_COLUMNS = ('object_id', 'hand', 'candidate_id', 'status', 'force_closure')


def find_tables(data_dir):
    """All CSV files under a directory, sorted.

    Parameters
    ----------
    data_dir : str or Path

    Returns
    -------
    list of Path
    """
    data_dir = Path(data_dir)
    if not data_dir.is_dir():
        raise InputError(f'data directory {str(data_dir)!r} does not exist')
    return sorted(p for p in data_dir.rglob('*.csv') if p.is_file())


def metric_frame(table, source='', ok_only=True):
    """Select the metric and id columns of one dataset table.

    Parameters
    ----------
    table : pandas.DataFrame
        A candidate or try table (or any table with some of the columns ``QA1..QD2``).
    source : str
        Stored in the ``source`` column so rows can be traced back to their file.
    ok_only : bool
        Drop rows whose ``status`` column exists and is not ``'ok'`` (candidates that collided or
        made no contact have no grasp to evaluate).

    Returns
    -------
    pandas.DataFrame or None
        Columns: the metric names found (float, NaN where undefined), the id columns found,
        ``source``. None when the table has no metric column.
    """
    metrics = [name for name in METRIC_NAMES if name in table.columns]
    if not metrics:
        return None
    if ok_only and 'status' in table.columns:
        table = table[table['status'].astype(str) == 'ok']
    frame = pd.DataFrame(index=table.index)
    for name in METRIC_NAMES:
        frame[name] = (pd.to_numeric(table[name], errors='coerce') if name in table.columns
                       else np.nan)
    for name in ID_COLUMNS:
        if name in table.columns:
            frame[name] = table[name].values
    frame['source'] = source
    return frame.reset_index(drop=True)


def load_metric_table(data_dir, ok_only=True):
    """Read every CSV under ``data_dir`` that has metric columns into one table.

    Parameters
    ----------
    data_dir : str or Path
        A directory holding ``candidates.csv`` and/or ``tries.csv`` (any other CSV with metric
        columns is read as well; CSVs without metric columns are skipped).
    ok_only : bool
        See :func:`metric_frame`.

    Returns
    -------
    pandas.DataFrame
        One row per grasp: ``QA1..QD2`` (float), the id columns present, ``source`` (file path
        relative to ``data_dir``).

    Raises
    ------
    InputError
        No CSV, no metric column in any CSV, or no rows left.
    """
    data_dir = Path(data_dir)
    paths = find_tables(data_dir)
    if not paths:
        raise InputError(f'no CSV file found under {str(data_dir)!r}')
    frames = []
    for path in paths:
        try:
            table = pd.read_csv(path, low_memory=False)
        except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
            raise InputError(f'cannot read {str(path)!r}: {str(exc).splitlines()[0]}') from None
        frame = metric_frame(table, source=str(path.relative_to(data_dir)), ok_only=ok_only)
        if frame is not None and len(frame):
            frames.append(frame)
    if not frames:
        raise InputError(f'no CSV under {str(data_dir)!r} has metric rows (columns '
                         f'{METRIC_NAMES[0]}..{METRIC_NAMES[-1]})')
    return pd.concat(frames, ignore_index=True)
