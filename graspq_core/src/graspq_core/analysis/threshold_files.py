"""Threshold files written by the variability analysis, one per normalisation method.

The files are ``graspq-thresholds/1`` documents written and read through
:class:`graspq_core.metrics.normalization.Normalizer`, so they load straight into the metrics'
normalisation (``t_min``, ``t_max`` and ``t50`` per metric; the raw median is
``t_min + t50 * (t_max - t_min)``). Metrics whose thresholds coincide (constant data) are left
out of a file, as the normaliser requires ``t_min < t_max``.
"""

from pathlib import Path

import numpy as np

from graspq_core.analysis.variability import THRESHOLD_METHODS, normalizer
from graspq_core.constants import METRIC_NAMES
from graspq_core.metrics.normalization import Normalizer


def threshold_document(stats, method, source=''):
    """The ``graspq-thresholds/1`` document of one method's thresholds.

    Parameters
    ----------
    stats : pandas.DataFrame
        Output of :func:`graspq_core.analysis.variability.summary_statistics`.
    method : {'range', 'mean_std', 'percentiles'}
    source : str
        Description stored in the file.

    Returns
    -------
    dict
    """
    fitted = normalizer(stats, method)
    n = int(stats['n'].max()) if len(stats) else 0
    fitted.source_ = source or f'graspq analyze variability ({method}, up to {n} grasps per metric)'
    return fitted.to_dict()


def write_threshold_files(stats, out_dir, source=''):
    """Write ``thresholds_<method>.json`` for the three methods.

    Parameters
    ----------
    stats : pandas.DataFrame
        Output of :func:`graspq_core.analysis.variability.summary_statistics`.
    out_dir : str or Path
    source : str

    Returns
    -------
    dict method -> Path
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {}
    for method in THRESHOLD_METHODS:
        path = out_dir / f'thresholds_{method}.json'
        doc = threshold_document(stats, method, source)
        if doc['metrics']:
            Normalizer.from_dict(doc, str(path)).to_file(path)
            paths[method] = path
    return paths


def ranges_and_medians(normalizer):
    """``(ranges, medians)`` of a fitted Normalizer.

    Returns
    -------
    ranges : dict name -> (T_min, T_max), metrics with thresholds only
    medians : dict name -> float, raw P50 = ``t_min + t50 * (t_max - t_min)``
    """
    ranges, medians = {}, {}
    for m, name in enumerate(METRIC_NAMES):
        lo, hi, t50 = normalizer.t_min_[m], normalizer.t_max_[m], normalizer.t50_[m]
        if np.isfinite(lo) and np.isfinite(hi):
            ranges[name] = (float(lo), float(hi))
            if np.isfinite(t50):
                medians[name] = float(lo + t50 * (hi - lo))
    return ranges, medians


def read_threshold_file(path=None):
    """Thresholds and medians from a ``graspq-thresholds/1`` file.

    Parameters
    ----------
    path : str or Path or None
        None: the shipped default (the thesis's P10 / P90, Tables 4.14 / 4.15).

    Returns
    -------
    ranges : dict name -> (T_min, T_max)
    medians : dict name -> float
    source : str
    """
    normalizer = Normalizer.default() if path is None else Normalizer.from_file(path)
    ranges, medians = ranges_and_medians(normalizer)
    return ranges, medians, normalizer.source_
