import pytest

from graspq_core.bags.sample import write_sample_bag


@pytest.fixture(scope='session')
def sample_bag(tmp_path_factory):
    """A bag of 5 sample tries with streams, merged every 2 tries: (path, records)."""
    path = tmp_path_factory.mktemp('bags') / 'sample'
    records = write_sample_bag(path, n_tries=5, tries_per_file=2)
    return path, records
