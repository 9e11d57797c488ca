"""Fixtures of the analysis tests: synthetic metric tables with known structure."""

import numpy as np
import pandas as pd
import pytest

NAMES = ('QA1', 'QA2', 'QA3', 'QB1', 'QB2', 'QB3', 'QC1', 'QC2', 'QD1', 'QD2')


def synthetic_metrics(n, seed=0):
    """(n, 10) metric table: QA3 is a monotone function of QA1, the others independent."""
    rng = np.random.default_rng(seed)
    qa1 = rng.gamma(2.0, 0.2, n)
    table = {
        'QA1': qa1,
        'QA2': rng.exponential(10.0, n),
        'QA3': np.sqrt(qa1) * 0.5,
        'QB1': rng.normal(0.6, 0.2, n),
        'QB2': rng.beta(1.5, 13.0, n),
        'QB3': rng.normal(0.47, 0.17, n),
        'QC1': rng.exponential(0.03, n),
        'QC2': rng.exponential(0.02, n),
        'QD1': rng.uniform(0, 1, n),
        'QD2': rng.exponential(0.05, n),
    }
    return pd.DataFrame(table)


@pytest.fixture
def metric_dir(tmp_path):
    """A data directory with candidates.csv (two hands, some failed rows) and tries.csv."""
    data = tmp_path / 'data'
    data.mkdir()
    cands = synthetic_metrics(400, seed=1)
    cands.insert(0, 'status', 'ok')
    cands.insert(0, 'hand', np.where(np.arange(400) % 2 == 0, 'barrett', 'sdh'))
    cands.insert(0, 'object_id', 'bottle')
    cands.insert(0, 'candidate_id', [f'c{i}' for i in range(400)])
    cands.loc[:9, 'status'] = 'in_collision'
    cands.loc[:9, list(NAMES)] = np.nan
    cands.loc[10:19, 'QB2'] = np.nan      # undefined for some grasps, as with two contacts
    cands.to_csv(data / 'candidates.csv', index=False)
    tries = synthetic_metrics(100, seed=2)
    tries.insert(0, 'score', 'SUCCESS')
    tries.insert(0, 'hand', 'barrett')
    tries.insert(0, 'try_id', [f't{i}' for i in range(100)])
    tries.to_csv(data / 'tries.csv', index=False)
    (data / 'notes.csv').write_text('a,b\n1,2\n')   # no metric columns: skipped
    return data


@pytest.fixture(scope='session')
def tiny_model(tmp_path_factory):
    """A small success model trained on SYNTHETIC try tables (hand benchmark and sweep tests)."""
    from graspq_core.learning import GraspSuccessPredictor, save_model
    from graspq_core.learning.synthetic import synthetic_campaign
    table = synthetic_campaign(n_objects=3, candidates_per_object=8, seed=0)
    predictor = GraspSuccessPredictor(classifier='logreg', grid='none', n_splits=3).fit(table)
    path = tmp_path_factory.mktemp('model') / 'tiny'
    save_model(predictor, str(path))
    return str(path)
