"""Normalisation (thesis eq. 4.1) and grades (Table 4.15) of metric values.

Q_N = (Q - T_min) / (T_max - T_min), not clipped; grade bad when Q_N < 0, fair when
0 <= Q_N < T50, good when T50 <= Q_N <= 1, great when Q_N > 1, T50 being the normalised median.
Thresholds live in JSON files (``graspq-thresholds/1``); the shipped default is the thesis's
P10 / P90 (Table 4.14) with its T50 (Table 4.15).

This module is the one home of thresholds and grades: the variability analysis derives its
tables (thesis 4.14, 4.15) through :meth:`Normalizer.from_statistics`, ``graspq thresholds``
through :meth:`Normalizer.fit`, with the same rules (:func:`limits`). The standard deviation of
``mean_std`` is the sample one (``ddof=1``, MATLAB's ``std``, the thesis's tool).
"""

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from graspq_core.constants import METRIC_NAMES
from graspq_core.errors import InputError
from graspq_core.files import atomic_write

GRADES = ('bad', 'fair', 'good', 'great')
METHODS = ('percentiles', 'range', 'mean_std')
#: Delta degrees of freedom of the standard deviation (the sample std, as MATLAB's ``std``).
STD_DDOF = 1
#: The statistics each threshold method reads (besides the median).
_NEEDED = {'percentiles': ('low', 'high'), 'range': ('min', 'max'), 'mean_std': ('mean', 'std')}
FORMAT = 'graspq-thresholds/1'
THRESHOLDS_DIR = Path(__file__).resolve().parent.parent / 'data' / 'thresholds'
DEFAULT_THRESHOLDS = THRESHOLDS_DIR / 'thesis_p10_p90.json'


def normalize(values, t_min, t_max):
    """Thesis eq. 4.1: ``Q_N = (Q - T_min) / (T_max - T_min)``, not clipped.

    Parameters
    ----------
    values : array_like float
    t_min, t_max : float or array_like broadcastable to ``values``

    Returns
    -------
    ndarray float, same shape; NaN where ``T_max == T_min`` or a threshold is NaN
    """
    values = np.asarray(values, dtype=float)
    span = np.asarray(t_max, dtype=float) - np.asarray(t_min, dtype=float)
    with np.errstate(divide='ignore', invalid='ignore'):
        return np.where(span != 0, (values - t_min) / np.where(span != 0, span, 1.0), np.nan)


def grade_codes(normalized, t50):
    """Grade indices into :data:`GRADES` of normalised values (Table 4.15), -1 where NaN.

    Parameters
    ----------
    normalized : (..., m) float
    t50 : (m,) float or float, the normalised medians

    Returns
    -------
    (..., m) int
    """
    q = np.asarray(normalized, dtype=float)
    t50 = np.asarray(t50, dtype=float)
    codes = np.where(q < 0, 0, np.where(q < t50, 1, np.where(q <= 1, 2, 3)))
    return np.where(np.isnan(q) | np.isnan(t50), -1, codes)


def statistics(values, low=10.0, high=90.0):
    """The statistics the threshold rules need, of finite values.

    Returns
    -------
    dict: min, max, mean, std (ddof :data:`STD_DDOF`), median, low, high (percentiles ``low`` and
    ``high``); NaN everywhere when ``values`` has no finite entry
    """
    x = np.asarray(values, dtype=float).ravel()
    x = x[np.isfinite(x)]
    if x.size == 0:
        return dict.fromkeys(('min', 'max', 'mean', 'std', 'median', 'low', 'high'), math.nan)
    p_low, median, p_high = np.percentile(x, [low, 50.0, high])
    std = float(np.std(x, ddof=STD_DDOF)) if x.size > STD_DDOF else math.nan
    return {'min': float(x.min()), 'max': float(x.max()), 'mean': float(x.mean()), 'std': std,
            'median': float(median), 'low': float(p_low), 'high': float(p_high)}


def limits(method, stats, k=1.0):
    """(T_min, T_max) of one threshold method (thesis 4.2.2) from a metric's statistics.

    Parameters
    ----------
    method : 'percentiles' (the ``low`` / ``high`` percentiles, thesis P10 / P90), 'range'
        (min / max, "Full Range") or 'mean_std' (mean -/+ ``k`` std, "Soft Statistics")
    stats : mapping with the keys of :func:`statistics`
    """
    if method == 'percentiles':
        return float(stats['low']), float(stats['high'])
    if method == 'range':
        return float(stats['min']), float(stats['max'])
    if method == 'mean_std':
        return float(stats['mean'] - k * stats['std']), float(stats['mean'] + k * stats['std'])
    raise InputError(f'unknown threshold method {method!r} (use {", ".join(METHODS)})')


class Normalizer:
    """Thresholds per metric: fit them on a table of values, or load them from a file.

    Parameters
    ----------
    method : {'percentiles', 'range', 'mean_std'}
        T_min, T_max = the ``low`` / ``high`` percentiles, the minimum / maximum, or
        mean -/+ ``k`` standard deviations.
    low, high : float, percent, for ``'percentiles'``
    k : float, for ``'mean_std'``

    Attributes (after :meth:`fit` or :meth:`from_file`)
    ----------
    t_min_, t_max_, t50_ : (10,) float, in :data:`METRIC_NAMES` order; NaN for a metric without
        thresholds (its normalised value is NaN and its grade None)
    source_ : str
    """

    def __init__(self, method='percentiles', low=10.0, high=90.0, k=1.0):
        self.method = method
        self.low = low
        self.high = high
        self.k = k

    # ---------------------------------------------------------------- fitting and files

    def fit(self, table):
        """Derive thresholds from metric values.

        Parameters
        ----------
        table : mapping name -> (N,) float (a pandas DataFrame works), columns named QA1..QD2;
            missing columns and NaN values are skipped.

        Returns
        -------
        self
        """
        self._check_method()
        columns = list(table.keys()) if hasattr(table, 'keys') else []
        self.t_min_, self.t_max_, self.t50_ = (np.full(len(METRIC_NAMES), np.nan) for _ in range(3))
        self.skipped_ = {}
        rows = 0
        for m, name in enumerate(METRIC_NAMES):
            if name not in columns:
                self.skipped_[name] = 'no column'
                continue
            try:
                values = np.asarray(table[name], dtype=float).ravel()
            except (TypeError, ValueError):
                raise InputError(f'column {name} is not numeric') from None
            rows = max(rows, values.size)
            stats = statistics(values, self.low, self.high)
            if not np.isfinite(stats['median']):
                self.skipped_[name] = 'no finite values'
                continue
            self._set(m, name, stats)
        if not np.isfinite(self.t_min_).any():
            raise InputError('no metric column (QA1..QD2) with usable values in the table')
        self.source_ = f'fitted ({self._describe()}) on {rows} rows'
        return self

    def _check_method(self):
        if self.method not in METHODS:
            raise InputError(f'unknown threshold method {self.method!r} (use {", ".join(METHODS)})')
        if self.method == 'percentiles' and not 0 <= self.low < self.high <= 100:
            raise InputError(f'percentiles need 0 <= low < high <= 100, '
                             f'got {self.low}, {self.high}')
        if self.method == 'mean_std' and not self.k > 0:
            raise InputError(f'k must be > 0, got {self.k}')

    def _set(self, m, name, stats):
        lo, hi = limits(self.method, stats, self.k)
        if not hi > lo:
            self.skipped_[name] = f'all thresholds equal ({lo:g})'
            return
        self.t_min_[m], self.t_max_[m] = lo, hi
        self.t50_[m] = (stats['median'] - lo) / (hi - lo)

    @classmethod
    def from_statistics(cls, stats, method='percentiles', k=1.0):
        """Thresholds from per-metric summary statistics (e.g. the thesis's Table 4.3).

        Parameters
        ----------
        stats : DataFrame indexed by metric name with columns min, max, mean, std, median, p10,
            p90 (:func:`graspq_core.analysis.variability.summary_statistics`)
        method : see :func:`limits`; percentiles are P10 / P90 here

        Returns
        -------
        Normalizer, fitted
        """
        self = cls(method=method, k=k)
        self._check_method()
        self.t_min_, self.t_max_, self.t50_ = (np.full(len(METRIC_NAMES), np.nan) for _ in range(3))
        self.skipped_ = {}
        for m, name in enumerate(METRIC_NAMES):
            if name not in stats.index:
                self.skipped_[name] = 'no statistics'
                continue
            row = stats.loc[name]
            values = {key: float(row[key]) for key in ('min', 'max', 'mean', 'std', 'median')}
            values.update(low=float(row['p10']), high=float(row['p90']))
            needed = ('median',) + _NEEDED[method]
            if not all(np.isfinite(values[key]) for key in needed):
                self.skipped_[name] = 'no finite statistics'
                continue
            self._set(m, name, values)
        self.source_ = f'from summary statistics ({self._describe()})'
        return self

    def thresholds(self):
        """dict metric name -> (T_min, T_max, T50) of the metrics with thresholds."""
        return {name: (float(self.t_min_[m]), float(self.t_max_[m]), float(self.t50_[m]))
                for m, name in enumerate(METRIC_NAMES) if np.isfinite(self.t_min_[m])}

    def _describe(self):
        if self.method == 'percentiles':
            return f'P{self.low:g} / P{self.high:g}'
        if self.method == 'range':
            return 'min / max'
        return f'mean -/+ {self.k:g} std'

    @classmethod
    def from_file(cls, path):
        """Load a ``graspq-thresholds/1`` JSON file (as written by :meth:`to_file`)."""
        path = Path(path)
        try:
            doc = json.loads(path.read_text())
        except OSError as exc:
            raise InputError(f'cannot read thresholds {path}: {exc.strerror}') from None
        except json.JSONDecodeError as exc:
            raise InputError(f'{path} is not JSON: {exc.msg} at line {exc.lineno}') from None
        return cls.from_dict(doc, str(path))

    @classmethod
    def from_dict(cls, doc, where='thresholds'):
        """Build a fitted normaliser from the parsed JSON of a thresholds file."""
        if not isinstance(doc, dict) or doc.get('format') != FORMAT:
            raise InputError(f'{where} is not a {FORMAT} file')
        metrics = doc.get('metrics')
        if not isinstance(metrics, dict):
            raise InputError(f'{where} has no "metrics" object')
        unknown = set(metrics) - set(METRIC_NAMES)
        if unknown:
            raise InputError(f'{where}: unknown metric(s) {", ".join(sorted(unknown))}')
        self = cls(method=doc.get('method', 'percentiles'), low=doc.get('low', 10.0),
                   high=doc.get('high', 90.0), k=doc.get('k', 1.0))
        self.t_min_, self.t_max_, self.t50_ = (np.full(len(METRIC_NAMES), np.nan) for _ in range(3))
        for m, name in enumerate(METRIC_NAMES):
            if name not in metrics:
                continue
            entry = metrics[name]
            try:
                lo, hi, mid = (float(entry[key]) for key in ('t_min', 't_max', 't50'))
            except (TypeError, KeyError, ValueError):
                raise InputError(f'{where}: {name} needs numbers t_min, t_max, t50') from None
            if not (math.isfinite(lo) and math.isfinite(hi) and math.isfinite(mid) and hi > lo):
                raise InputError(f'{where}: {name} needs finite t_min < t_max and a finite t50')
            self.t_min_[m], self.t_max_[m], self.t50_[m] = lo, hi, mid
        self.skipped_ = {}
        self.source_ = str(doc.get('source', where))
        return self

    @classmethod
    def default(cls):
        """The thesis thresholds: P10 / P90 of Table 4.14 and T50 of Table 4.15."""
        return _default()

    def to_dict(self):
        """The ``graspq-thresholds/1`` document of these thresholds."""
        doc = {'format': FORMAT, 'method': self.method}
        if self.method == 'percentiles':
            doc.update(low=self.low, high=self.high)
        elif self.method == 'mean_std':
            doc['k'] = self.k
        doc['source'] = self.source_
        doc['metrics'] = {name: {'t_min': float(self.t_min_[m]), 't_max': float(self.t_max_[m]),
                                 't50': float(self.t50_[m])}
                          for m, name in enumerate(METRIC_NAMES) if np.isfinite(self.t_min_[m])}
        return doc

    def to_file(self, path):
        with atomic_write(path) as handle:
            handle.write(json.dumps(self.to_dict(), indent=2) + '\n')

    # ---------------------------------------------------------------- applying

    def transform(self, values):
        """Normalised values.

        Parameters
        ----------
        values : (..., 10) float in :data:`METRIC_NAMES` order, or dict name -> float

        Returns
        -------
        same kind as ``values``
        """
        if isinstance(values, dict):
            row = np.array([values.get(name, np.nan) for name in METRIC_NAMES], dtype=float)
            return dict(zip(METRIC_NAMES, self.transform(row).tolist()))
        return normalize(values, self.t_min_, self.t_max_)

    def grade_codes(self, normalized):
        """Grade indices into :data:`GRADES` (-1 where the value or thresholds are NaN).

        Parameters
        ----------
        normalized : (..., 10) float

        Returns
        -------
        (..., 10) int
        """
        return grade_codes(normalized, self.t50_)

    def grades(self, normalized):
        """Grades of normalised values: dict name -> 'bad' | 'fair' | 'good' | 'great' | None.

        Parameters
        ----------
        normalized : (10,) float or dict name -> float
        """
        if isinstance(normalized, dict):
            normalized = [normalized.get(name, np.nan) for name in METRIC_NAMES]
        return {name: (GRADES[c] if c >= 0 else None)
                for name, c in zip(METRIC_NAMES, self.grade_codes(normalized).tolist())}


_DEFAULT: list[Any] = []


def _default():
    if not _DEFAULT:
        _DEFAULT.append(Normalizer.from_file(DEFAULT_THRESHOLDS))
    return _DEFAULT[0]


def grade_name(code):
    """'bad' | 'fair' | 'good' | 'great' for a grade code, None for -1."""
    return GRADES[code] if code >= 0 else None
