"""Metric variability: summary statistics, normalisation thresholds and grades (thesis 4.2, 6.2).

Conventions (docs/analysis.md): non-finite values are left out per metric; ``std`` is the sample
standard deviation (``ddof=1``, as MATLAB's ``std``); percentiles use numpy's default linear
interpolation. The three threshold methods of thesis 4.2.2, named as in
:mod:`graspq_core.metrics.normalization`, are

=============  ==================  ===========  ===========================
method         thesis name         T_min        T_max
=============  ==================  ===========  ===========================
range          Full Range          min          max
mean_std       Soft Statistics     mean - std   mean + std
percentiles    Percentiles         P10          P90   (the thesis's choice)
=============  ==================  ===========  ===========================

and the grades of Table 4.15 are, on ``Q_N = (Q - T_min) / (T_max - T_min)`` (eq. 4.1):
bad ``Q_N < 0``, fair ``0 <= Q_N < T50``, good ``T50 <= Q_N <= 1``, great ``Q_N > 1``, where
``T50`` is the normalised median. The rules live in :mod:`graspq_core.metrics.normalization`
(the normaliser), which these tables only call.
"""

import numpy as np
import pandas as pd

from graspq_core.constants import METRIC_NAMES
from graspq_core.errors import InputError
from graspq_core.metrics.normalization import STD_DDOF, Normalizer

#: Column order of :func:`summary_statistics` (Table 4.3 plus the count).
STAT_COLUMNS = ('n', 'min', 'max', 'mean', 'std', 'median', 'p10', 'p90')

#: Threshold methods, in the order of thesis Table 4.14 (rules:
#: :func:`graspq_core.metrics.normalization.limits`).
THRESHOLD_METHODS = ('range', 'mean_std', 'percentiles')

#: Thesis Table 4.3 (882,000 grasps, 7 hands, 126 objects), for side-by-side comparison.
THESIS_TABLE_4_3 = pd.DataFrame(
    [[0.0, 1.8773, 0.4218, 0.3747, 0.3137, 0.0398, 0.9820],
     [0.0, 735.5761, 12.9225, 24.4199, 3.4270, 0.0671, 35.6456],
     [0.0, 0.9997, 0.2104, 0.2131, 0.1486, 0.0267, 0.4323],
     [-0.1365, 0.9987, 0.5808, 0.2248, 0.6175, 0.2764, 0.8423],
     [0.0, 0.9992, 0.0953, 0.0732, 0.0770, 0.0237, 0.1907],
     [0.0001, 0.9988, 0.4756, 0.1715, 0.4653, 0.2648, 0.6892],
     [0.0, 0.2804, 0.0282, 0.0364, 0.0136, 0.0000, 0.0803],
     [0.0, 0.9988, 0.0200, 0.0271, 0.0104, 0.0013, 0.0499],
     [0.0, 1.0000, 0.4631, 0.2355, 0.3925, 0.2116, 0.8636],
     [0.0, 0.9954, 0.0528, 0.1381, 0.0021, 0.0000, 0.1839]],
    index=pd.Index(METRIC_NAMES, name='metric'),
    columns=['min', 'max', 'mean', 'std', 'median', 'p10', 'p90'])


def metric_columns(values, metric_names=None):
    """The metric values as a float DataFrame with one column per metric.

    Parameters
    ----------
    values : pandas.DataFrame, dict name -> (n,) array, or (n, m) array
    metric_names : sequence of str or None
        Columns to take (DataFrame / dict) or names of the array's columns. Default: the metric
        names present (``METRIC_NAMES`` order), or ``METRIC_NAMES`` for an array with ten columns.

    Returns
    -------
    pandas.DataFrame, (n, m) float
    """
    if isinstance(values, np.ndarray) or isinstance(values, list):
        array = np.asarray(values, dtype=float)
        if array.ndim == 1:
            array = array[:, None]
        if array.ndim != 2:
            raise InputError(f'metric values must be a 2-d array, got shape {array.shape}')
        names = list(metric_names) if metric_names is not None else (
            list(METRIC_NAMES) if array.shape[1] == len(METRIC_NAMES)
            else [f'm{i}' for i in range(array.shape[1])])
        if len(names) != array.shape[1]:
            raise InputError(f'{len(names)} metric names for {array.shape[1]} columns')
        return pd.DataFrame(array, columns=names)
    frame = pd.DataFrame(values)
    names = list(metric_names) if metric_names is not None else [
        name for name in METRIC_NAMES if name in frame.columns]
    missing = [name for name in names if name not in frame.columns]
    if missing or not names:
        raise InputError(f'metric columns missing: {", ".join(missing) or "all"}')
    return frame[names].apply(pd.to_numeric, errors='coerce').astype(float)


def summary_statistics(values, metric_names=None, ddof=STD_DDOF):
    """Per-metric count, min, max, mean, std, median, P10 and P90 (thesis Table 4.3).

    Parameters
    ----------
    values : pandas.DataFrame, dict or (n, m) float array
        Raw metric values, one row per grasp; NaN / inf are left out per metric.
    metric_names : sequence of str or None
        See :func:`metric_columns`.
    ddof : int
        Delta degrees of freedom of the standard deviation.

    Returns
    -------
    pandas.DataFrame
        Index: metric names; columns :data:`STAT_COLUMNS`. A metric without finite values gets
        ``n = 0`` and NaN elsewhere.
    """
    frame = metric_columns(values, metric_names)
    rows = []
    for name in frame.columns:
        x = frame[name].to_numpy()
        x = x[np.isfinite(x)]
        if len(x) == 0:
            rows.append([0] + [np.nan] * (len(STAT_COLUMNS) - 1))
            continue
        p10, median, p90 = np.percentile(x, [10, 50, 90])
        std = np.std(x, ddof=ddof) if len(x) > ddof else np.nan
        rows.append([len(x), x.min(), x.max(), x.mean(), std, median, p10, p90])
    table = pd.DataFrame(rows, index=pd.Index(frame.columns, name='metric'),
                         columns=list(STAT_COLUMNS))
    table['n'] = table['n'].astype(int)
    return table


def statistics_by_group(table, by='hand', metric_names=None, ddof=STD_DDOF):
    """Summary statistics per group, one table per metric (thesis Tables 6.1-6.7).

    Parameters
    ----------
    table : pandas.DataFrame
        Metric columns plus the column ``by``.
    by : str
        Grouping column, e.g. ``'hand'`` or ``'object_id'``.

    Returns
    -------
    dict metric name -> pandas.DataFrame
        Index: group values (sorted); columns :data:`STAT_COLUMNS`.
    """
    if by not in table.columns:
        raise InputError(f'no column {by!r} to group by')
    names = list(metric_columns(table, metric_names).columns)
    per_group = {group: summary_statistics(rows, names, ddof=ddof)
                 for group, rows in table.groupby(by, sort=True)}
    result = {}
    for name in names:
        frame = pd.DataFrame({group: stats.loc[name] for group, stats in per_group.items()}).T
        frame.index.name = by
        frame['n'] = frame['n'].astype(int)
        result[name] = frame[list(STAT_COLUMNS)]
    return result


def normalizer(stats, method='percentiles'):
    """The :class:`~graspq_core.metrics.Normalizer` of one threshold method, fitted on the summary
    statistics (the normaliser holds the rules; this is only the entry from a statistics table).

    Parameters
    ----------
    stats : pandas.DataFrame
        Output of :func:`summary_statistics`.
    method : {'range', 'mean_std', 'percentiles'}
    """
    return Normalizer.from_statistics(stats, method)


def thresholds(stats, method='percentiles'):
    """Normalisation thresholds of one method.

    Parameters
    ----------
    stats : pandas.DataFrame
        Output of :func:`summary_statistics`.
    method : {'range', 'mean_std', 'percentiles'}

    Returns
    -------
    dict metric name -> (T_min, T_max) floats, for the metrics with thresholds
    """
    return {name: (lo, hi) for name, (lo, hi, _) in normalizer(stats, method).thresholds().items()}


def threshold_table(stats):
    """The thresholds of all three methods side by side (thesis Table 4.14).

    Parameters
    ----------
    stats : pandas.DataFrame
        Output of :func:`summary_statistics`.

    Returns
    -------
    pandas.DataFrame
        Index: metrics; columns ``<method>_min``, ``<method>_max`` for each method (NaN where a
        method has no thresholds), then ``n``.
    """
    table = pd.DataFrame(index=stats.index)
    for method in THRESHOLD_METHODS:
        pairs = thresholds(stats, method)
        table[f'{method}_min'] = [pairs.get(name, (np.nan, np.nan))[0] for name in stats.index]
        table[f'{method}_max'] = [pairs.get(name, (np.nan, np.nan))[1] for name in stats.index]
    table['n'] = stats['n']
    return table


def grade_table(stats, method='percentiles'):
    """Grade ranges per metric (thesis Table 4.15).

    Parameters
    ----------
    stats : pandas.DataFrame
        Output of :func:`summary_statistics`.
    method : str
        Threshold method used for the normalisation (the thesis uses ``'percentiles'``).

    Returns
    -------
    pandas.DataFrame
        Index: metrics with thresholds; columns ``t_min``, ``t_max`` (raw thresholds), ``median``
        (raw), ``t50`` (normalised median, the fair/good boundary) and the four ranges on ``Q_N``
        as text: ``bad`` ``(-inf, 0)``, ``fair`` ``[0, T50)``, ``good`` ``[T50, 1]``, ``great``
        ``(1, inf)``.
    """
    rows, names = [], []
    for name, (t_min, t_max, t50) in normalizer(stats, method).thresholds().items():
        names.append(name)
        rows.append([t_min, t_max, stats.loc[name, 'median'], t50, '(-inf, 0)',
                     f'[0, {t50:.4f})', f'[{t50:.4f}, 1]', '(1, inf)'])
    return pd.DataFrame(rows, index=pd.Index(names, name=stats.index.name),
                        columns=['t_min', 't_max', 'median', 't50', 'bad', 'fair', 'good',
                                 'great'])
