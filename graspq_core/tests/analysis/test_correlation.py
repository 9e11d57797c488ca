import numpy as np
import pandas as pd
import pytest
from scipy import stats

from graspq_core.analysis.correlation import (
    correlated_groups, correlation_matrices, independent_set, markdown_matrix, strong_pairs)
from graspq_core.errors import InputError

THESIS_SPEARMAN_LOWER = """
1
0.86 1
0.98 0.79 1
-0.04 0.09 -0.05 1
0.26 0.34 0.21 0.08 1
-0.13 -0.22 -0.07 0.03 0.00 1
0.34 0.46 0.26 0.19 0.27 -0.02 1
0.49 0.56 0.44 0.23 0.39 -0.02 0.59 1
-0.22 -0.31 -0.19 -0.01 0.18 0.11 0.19 0.31 1
-0.28 -0.24 -0.28 0.05 0.08 -0.06 0.06 0.32 0.48 1
"""
NAMES = ['QA1', 'QA2', 'QA3', 'QB1', 'QB2', 'QB3', 'QC1', 'QC2', 'QD1', 'QD2']


def thesis_spearman():
    m = np.zeros((10, 10))
    for i, line in enumerate(THESIS_SPEARMAN_LOWER.strip().splitlines()):
        values = [float(v) for v in line.split()]
        m[i, :len(values)] = values
    m = m + m.T - np.eye(10)
    return pd.DataFrame(m, index=NAMES, columns=NAMES)


def test_identical_columns_correlate_one_and_group():
    rng = np.random.default_rng(0)
    a = rng.exponential(1.0, 300)
    frame = pd.DataFrame({'x': a, 'y': a.copy(), 'z': rng.normal(size=300)})
    mats = correlation_matrices(frame, ['x', 'y', 'z'])
    for corr in mats.values():
        assert corr.loc['x', 'y'] == pytest.approx(1.0)
        assert abs(corr.loc['x', 'z']) < 0.2
    groups = correlated_groups(mats['spearman'], 0.8)
    assert ['x', 'y'] in groups and ['z'] in groups
    selected, _ = independent_set(mats['spearman'], 0.8)
    assert selected == ['x', 'z']


def test_matches_scipy_with_missing_values():
    rng = np.random.default_rng(1)
    x = rng.normal(size=200)
    y = x ** 3 + rng.normal(scale=0.5, size=200)
    y[::5] = np.nan
    mats = correlation_matrices(pd.DataFrame({'x': x, 'y': y}), ['x', 'y'])
    ok = np.isfinite(y)
    assert mats['spearman'].loc['x', 'y'] == pytest.approx(stats.spearmanr(x[ok], y[ok])[0])
    assert mats['pearson'].loc['x', 'y'] == pytest.approx(stats.pearsonr(x[ok], y[ok])[0])


def test_monotone_nonlinear_is_full_spearman_not_pearson():
    x = np.linspace(0.01, 5, 100)
    mats = correlation_matrices({'a': x, 'b': np.exp(3 * x)}, ['a', 'b'])
    assert mats['spearman'].loc['a', 'b'] == pytest.approx(1.0)
    assert mats['pearson'].loc['a', 'b'] < 0.8


def test_thesis_matrix_keeps_qa1_of_group_a():
    corr = thesis_spearman()
    selected, groups = independent_set(corr, cut=0.7)
    assert ['QA1', 'QA2', 'QA3'] in groups
    assert selected == ['QA1', 'QB1', 'QB2', 'QB3', 'QC1', 'QC2', 'QD1', 'QD2']
    # a priority (e.g. lowest GSI_N) overrides the centrality rule
    chosen, _ = independent_set(corr, 0.7, priority={'QA1': 23.19, 'QA2': 30.12, 'QA3': 20.0})
    assert 'QA3' in chosen and 'QA1' not in chosen
    pairs = strong_pairs(corr, 0.7)
    assert (pairs.loc[0, 'a'], pairs.loc[0, 'b']) == ('QA1', 'QA3')


def test_constant_column_and_bad_cut():
    frame = {'a': np.arange(10.0), 'b': np.ones(10)}
    corr = correlation_matrices(frame, ['a', 'b'])['pearson']
    assert np.isnan(corr.loc['a', 'b'])
    assert correlated_groups(corr, 0.7) == [['a'], ['b']]
    assert 'nan' in markdown_matrix(corr)
    with pytest.raises(InputError):
        correlated_groups(corr, 1.5)
