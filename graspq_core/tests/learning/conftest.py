"""Fixtures of the learning tests: small SYNTHETIC campaigns (never real results)."""

import pytest

from graspq_core.learning import datasets
from graspq_core.learning.predictor import GraspSuccessPredictor
from graspq_core.learning.splits import train_test_indices
from graspq_core.learning.synthetic import synthetic_campaign, write_synthetic_campaign


@pytest.fixture(scope='session')
def syn_table():
    """Scored tries of 6 objects x 2 hands x 6 candidates x 2 orientations x 2 weights."""
    return datasets.prepare(synthetic_campaign(n_objects=6, candidates_per_object=6, seed=3))


@pytest.fixture(scope='session')
def syn_split(syn_table):
    return train_test_indices(syn_table, 'objects', seed=0)


@pytest.fixture(scope='session')
def fitted_predictor(syn_table, syn_split):
    train, _ = syn_split
    return GraspSuccessPredictor(classifier='tree', grid='small', cv_split='objects',
                                 seed=0).fit(syn_table.iloc[train])


@pytest.fixture(scope='session')
def syn_dirs(tmp_path_factory):
    """Two dataset directories with tries.csv and the SYNTHETIC marker."""
    root = tmp_path_factory.mktemp('syn_data')
    a, b = root / 'a', root / 'b'
    write_synthetic_campaign(str(a), n_objects=5, candidates_per_object=5, seed=11)
    write_synthetic_campaign(str(b), n_objects=3, candidates_per_object=5, seed=12)
    return str(a), str(b)
