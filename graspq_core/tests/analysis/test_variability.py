import numpy as np
import pytest

from graspq_core.analysis.dataset import load_metric_table
from graspq_core.analysis.variability import (
    THESIS_TABLE_4_3, grade_table, statistics_by_group, summary_statistics, threshold_table,
    thresholds)
from graspq_core.errors import InputError
from graspq_core.metrics import Normalizer
from graspq_core.metrics.normalization import GRADES, grade_codes, normalize


def test_statistics_match_numpy():
    rng = np.random.default_rng(3)
    x = rng.normal(2.0, 0.5, 1001)
    y = rng.exponential(1.0, 1001)
    y[::7] = np.nan
    stats = summary_statistics({'a': x, 'b': y}, ['a', 'b'])
    finite = y[np.isfinite(y)]
    for name, v in (('a', x), ('b', finite)):
        row = stats.loc[name]
        assert row['n'] == len(v)
        assert row['min'] == v.min() and row['max'] == v.max()
        assert row['mean'] == pytest.approx(v.mean())
        assert row['std'] == pytest.approx(np.std(v, ddof=1))
        assert row['median'] == pytest.approx(np.median(v))
        assert row['p10'] == pytest.approx(np.percentile(v, 10))
        assert row['p90'] == pytest.approx(np.percentile(v, 90))


def test_statistics_known_values():
    stats = summary_statistics(np.arange(11.0)[:, None], ['m'])
    row = stats.loc['m']
    assert (row['min'], row['max'], row['mean'], row['median']) == (0, 10, 5, 5)
    assert row['p10'] == pytest.approx(1.0) and row['p90'] == pytest.approx(9.0)
    assert row['std'] == pytest.approx(np.sqrt(11.0))


def test_all_nan_metric_has_zero_count():
    stats = summary_statistics({'a': [np.nan, np.inf], 'b': [1.0, 2.0]}, ['a', 'b'])
    assert stats.loc['a', 'n'] == 0 and np.isnan(stats.loc['a', 'mean'])
    assert stats.loc['b', 'n'] == 2


def test_thresholds_and_grades_reproduce_thesis_tables():
    table = threshold_table(THESIS_TABLE_4_3.assign(n=882000))
    # Table 4.14 soft statistics of QA2: 12.9225 -/+ 24.4199
    assert table.loc['QA2', 'mean_std_min'] == pytest.approx(-11.4974)
    assert table.loc['QA2', 'mean_std_max'] == pytest.approx(37.3424)
    assert table.loc['QB1', 'percentiles_min'] == pytest.approx(0.2764)
    assert table.loc['QA1', 'range_max'] == pytest.approx(1.8773)
    grades = grade_table(THESIS_TABLE_4_3)
    # normalised medians close to Table 4.15 (the thesis rounds its inputs)
    assert grades.loc['QB1', 't50'] == pytest.approx(0.6103, abs=0.01)
    assert grades.loc['QB3', 't50'] == pytest.approx(0.4679, abs=0.01)
    assert grades.loc['QD2', 't50'] == pytest.approx(0.0114, abs=0.005)


def test_grade_scale():
    q = np.array([-0.1, 0.0, 0.2, 0.3, 1.0, 1.2, np.nan])
    names = [GRADES[c] if c >= 0 else None for c in grade_codes(q, 0.3)]
    assert names == ['bad', 'fair', 'fair', 'good', 'good', 'great', None]


def test_thresholds_command_and_variability_agree():
    # graspq thresholds (Normalizer.fit on values) and graspq analyze variability (summary
    # statistics -> Normalizer.from_statistics) must give the same numbers for every method
    rng = np.random.default_rng(5)
    values = {name: rng.gamma(2.0, 0.1 * (k + 1), 37)
              for k, name in enumerate(('QA1', 'QB1', 'QC1'))}
    stats = summary_statistics(values)
    for method in ('range', 'mean_std', 'percentiles'):
        fitted = Normalizer(method=method).fit(values).thresholds()
        from_stats = thresholds(stats, method)
        assert set(fitted) == set(from_stats) == set(values)
        for name in values:
            assert fitted[name][:2] == pytest.approx(from_stats[name], rel=1e-12)
        grades = grade_table(stats, method)
        for name in values:
            assert grades.loc[name, 't50'] == pytest.approx(fitted[name][2], rel=1e-12)


def test_normalize_eq_4_1():
    assert normalize([0.5, 1.0], 0.0, 2.0).tolist() == [0.25, 0.5]
    assert np.isnan(normalize(1.0, 1.0, 1.0))


def test_unknown_threshold_method():
    with pytest.raises(InputError):
        thresholds(THESIS_TABLE_4_3, 'quartiles')


def test_statistics_by_hand(metric_dir):
    frame = load_metric_table(metric_dir)
    # 10 collided candidates dropped; tries kept; notes.csv skipped
    assert len(frame) == 390 + 100
    per_hand = statistics_by_group(frame, 'hand')
    assert list(per_hand['QA1'].index) == ['barrett', 'sdh']
    assert per_hand['QA1'].loc['barrett', 'n'] == 195 + 100
    barrett = frame[frame['hand'] == 'barrett']['QB2'].dropna()
    assert per_hand['QB2'].loc['barrett', 'mean'] == pytest.approx(barrett.mean())
    with pytest.raises(InputError):
        statistics_by_group(frame, 'gripper')


def test_load_metric_table_errors(tmp_path):
    with pytest.raises(InputError):
        load_metric_table(tmp_path / 'missing')
    with pytest.raises(InputError):
        load_metric_table(tmp_path)
    (tmp_path / 'x.csv').write_text('a,b\n1,2\n')
    with pytest.raises(InputError):
        load_metric_table(tmp_path)
