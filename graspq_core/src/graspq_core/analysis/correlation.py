"""Correlation between metrics and the groups of redundant ones (thesis 4.4, Table 4.18).

Raw (not normalised) values are correlated, pairwise over the rows where both metrics are finite.
Strongly correlated metrics are grouped as the connected components of the graph whose edges are
the pairs with ``|rho| >= cut`` (single linkage: a chain of strong pairs makes one group). The
suggested independent set keeps one representative per group: by default the member with the
largest summed ``|rho|`` to the other members (the one that stands best for the group), ties going
to the earlier metric in the table order. With the thesis's Spearman values this keeps QA1 of
{QA1, QA2, QA3}, as the thesis does.
"""

from typing import Any

import numpy as np
import pandas as pd
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from graspq_core.analysis.variability import metric_columns
from graspq_core.errors import InputError

#: Default |rho| for "strongly correlated": the thesis's "strong correlation" colour (>= 0.7).
DEFAULT_CUT = 0.7

METHODS = ('pearson', 'spearman')


def correlation_matrices(values, metric_names=None, methods=METHODS, min_periods=3):
    """Pearson and Spearman correlation matrices of the metrics.

    Parameters
    ----------
    values : pandas.DataFrame, dict or (n, m) float array
        Raw metric values, one row per grasp.
    metric_names : sequence of str or None
        See :func:`graspq_core.analysis.variability.metric_columns`.
    methods : sequence of {'pearson', 'spearman'}
    min_periods : int
        Pairs with fewer common finite rows get NaN.

    Returns
    -------
    dict method -> pandas.DataFrame, (m, m) float
        Symmetric, 1 on the diagonal for metrics that vary; NaN for a constant metric.
    """
    frame = metric_columns(values, metric_names).replace([np.inf, -np.inf], np.nan)
    bad = [m for m in methods if m not in METHODS]
    if bad:
        raise InputError(f'unknown correlation method {bad[0]!r}; use pearson or spearman')
    # pandas ranks (Spearman) within the rows each pair has in common
    return {method: frame.corr(method=method, min_periods=min_periods).clip(-1.0, 1.0)
            for method in methods}


def correlated_groups(corr, cut=DEFAULT_CUT):
    """Groups of strongly correlated metrics.

    Parameters
    ----------
    corr : pandas.DataFrame, (m, m)
        A correlation matrix (NaN counts as uncorrelated).
    cut : float in (0, 1]
        Pairs with ``|rho| >= cut`` are joined.

    Returns
    -------
    list of list of str
        The connected components, each in the matrix's order, ordered by their first member;
        singletons included.
    """
    if not 0 < cut <= 1:
        raise InputError(f'correlation cut must be in (0, 1], got {cut}')
    names = list(corr.index)
    strong = np.nan_to_num(np.abs(corr.to_numpy(dtype=float)), nan=0.0) >= cut
    np.fill_diagonal(strong, False)
    _, labels = connected_components(csr_matrix(strong), directed=False)
    groups: dict[Any, list[str]] = {}
    for name, label in zip(names, labels):
        groups.setdefault(label, []).append(name)
    return sorted(groups.values(), key=lambda g: names.index(g[0]))


def representative(corr, group, priority=None):
    """The member that stands for a group.

    Parameters
    ----------
    corr : pandas.DataFrame
    group : list of str
    priority : dict name -> float or None
        If given, the member with the smallest value wins (e.g. GSI_N to keep the least
        sensitive metric); otherwise the largest summed ``|rho|`` to the other members.

    Returns
    -------
    str
    """
    if len(group) == 1:
        return group[0]
    if priority is not None:
        return min(group, key=lambda name: (priority.get(name, np.inf), group.index(name)))
    block = np.nan_to_num(np.abs(corr.loc[group, group].to_numpy(dtype=float)), nan=0.0)
    np.fill_diagonal(block, 0.0)
    score = block.sum(axis=1)
    return group[int(np.argmax(score))]   # argmax takes the first of equal scores


def independent_set(corr, cut=DEFAULT_CUT, priority=None):
    """The suggested set of mutually non-redundant metrics.

    Parameters
    ----------
    corr : pandas.DataFrame, (m, m)
    cut : float
        See :func:`correlated_groups`.
    priority : dict or None
        See :func:`representative`.

    Returns
    -------
    selected : list of str
        One representative per group, in the matrix's order.
    groups : list of list of str
        The groups of :func:`correlated_groups`.
    """
    groups = correlated_groups(corr, cut)
    chosen = {representative(corr, group, priority) for group in groups}
    return [name for name in corr.index if name in chosen], groups


def markdown_matrix(corr, digits=2, lower=True):
    """A correlation matrix as a markdown table (lower triangle like Table 4.18).

    Parameters
    ----------
    corr : pandas.DataFrame
    digits : int
    lower : bool
        Leave the upper triangle blank.

    Returns
    -------
    str
    """
    names = list(corr.index)
    lines = ['| | ' + ' | '.join(names) + ' |', '|---' * (len(names) + 1) + '|']
    for i, a in enumerate(names):
        cells = []
        for j, b in enumerate(names):
            value = corr.loc[a, b]
            if lower and j > i:
                cells.append('')
            elif np.isnan(value):
                cells.append('nan')
            else:
                cells.append(f'{value:.{digits}f}')
        lines.append(f'| {a} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)


def strong_pairs(corr, cut=DEFAULT_CUT):
    """Pairs with ``|rho| >= cut``, strongest first.

    Returns
    -------
    pandas.DataFrame with columns ``a``, ``b``, ``rho``
    """
    names = list(corr.index)
    rows = [(a, b, float(corr.loc[a, b])) for i, a in enumerate(names) for b in names[i + 1:]
            if np.isfinite(corr.loc[a, b]) and abs(corr.loc[a, b]) >= cut]
    table = pd.DataFrame(rows, columns=['a', 'b', 'rho'])
    return table.reindex(table['rho'].abs().sort_values(ascending=False).index).reset_index(
        drop=True)
