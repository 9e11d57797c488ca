import json

import numpy as np
import pandas as pd
import pytest

from graspq_core.errors import InputError
from graspq_core.metrics import METRIC_NAMES, Normalizer
from graspq_core.metrics.normalization import THRESHOLDS_DIR


def test_default_thresholds_are_the_thesis_tables():
    norm = Normalizer.default()
    qa1 = METRIC_NAMES.index('QA1')
    assert (norm.t_min_[qa1], norm.t_max_[qa1], norm.t50_[qa1]) == (0.0398, 0.982, 0.2887)
    qd2 = METRIC_NAMES.index('QD2')
    assert (norm.t_min_[qd2], norm.t_max_[qd2], norm.t50_[qd2]) == (0.0, 0.1839, 0.0147)
    assert np.isfinite(norm.t_min_).all()


def test_normalisation_is_eq_4_1_unclipped():
    norm = Normalizer.default()
    out = norm.transform({'QA1': 0.982, 'QB1': 0.2764, 'QC2': 0.1})
    assert out['QA1'] == pytest.approx(1.0)
    assert out['QB1'] == pytest.approx(0.0)
    assert out['QC2'] == pytest.approx((0.1 - 0.0013) / (0.0499 - 0.0013))
    assert np.isnan(out['QD1'])


def test_grade_boundaries_of_table_4_15():
    norm = Normalizer.default()
    t50 = norm.t50_[0]
    cases = {-0.01: 'bad', 0.0: 'fair', t50 - 1e-9: 'fair', t50: 'good', 1.0: 'good',
             1.01: 'great'}
    for value, grade in cases.items():
        assert norm.grades({'QA1': value})['QA1'] == grade
    assert norm.grades({'QA1': np.nan})['QA1'] is None


def test_fit_methods_on_a_known_table():
    values = np.arange(101, dtype=float)                   # 0..100
    table = pd.DataFrame({'QA1': values, 'QB2': values * 2, 'other': values})
    pct = Normalizer('percentiles', low=10, high=90).fit(table)
    assert (pct.t_min_[0], pct.t_max_[0], pct.t50_[0]) == pytest.approx((10, 90, 0.5))
    rng = Normalizer('range').fit(table)
    assert (rng.t_min_[4], rng.t_max_[4]) == (0.0, 200.0)
    ms = Normalizer('mean_std', k=2).fit(table)
    assert ms.t_min_[0] == pytest.approx(50 - 2 * values.std(ddof=1))  # sample std, as MATLAB
    assert np.isnan(pct.t_min_[1]) and pct.skipped_['QA2'] == 'no column'


def test_fit_skips_nan_and_constant_columns():
    table = {'QA1': [1.0, np.nan, 3.0, 5.0], 'QC1': [0.0, 0.0, 0.0, 0.0]}
    norm = Normalizer('range').fit(table)
    assert (norm.t_min_[0], norm.t_max_[0]) == (1.0, 5.0)
    assert 'QC1' in norm.skipped_
    with pytest.raises(InputError):
        Normalizer('range').fit({'QC1': [0.0, 0.0]})
    with pytest.raises(InputError):
        Normalizer('median').fit(table)


def test_files_round_trip(tmp_path):
    norm = Normalizer('percentiles', low=5, high=95).fit({'QA1': np.linspace(0, 1, 50)})
    path = tmp_path / 't.json'
    norm.to_file(path)
    loaded = Normalizer.from_file(path)
    assert np.allclose(loaded.t_min_[:1], norm.t_min_[:1])
    assert np.isnan(loaded.t_min_[1:]).all()
    assert loaded.method == 'percentiles' and loaded.low == 5


def test_shipped_files_load():
    for path in THRESHOLDS_DIR.glob('*.json'):
        assert np.isfinite(Normalizer.from_file(path).t_min_).all(), path


@pytest.mark.parametrize('doc', [[], {'format': 'x'}, {'format': 'graspq-thresholds/1'},
                                 {'format': 'graspq-thresholds/1', 'metrics': {'QZ9': {}}},
                                 {'format': 'graspq-thresholds/1',
                                  'metrics': {'QA1': {'t_min': 1, 't_max': 0, 't50': 0}}}])
def test_bad_threshold_files_are_input_errors(tmp_path, doc):
    path = tmp_path / 'bad.json'
    path.write_text(json.dumps(doc))
    with pytest.raises(InputError):
        Normalizer.from_file(path)
    with pytest.raises(InputError):
        Normalizer.from_file(tmp_path / 'missing.json')
