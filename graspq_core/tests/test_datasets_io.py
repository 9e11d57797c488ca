import math

import pytest

from graspq_core.bags.sample import sample_try
from graspq_core.datasets_io import TRY_COLUMNS, read_tries_csv, try_row, write_tries_csv
from graspq_core.errors import InputError


def test_try_row_has_the_contract_columns_in_order():
    record = sample_try(0)
    row = try_row(record, candidate_metrics={'QA1': 0.5}, cluster_label='ROBUST')
    assert tuple(row) == TRY_COLUMNS
    assert row['gravity_x'] == record.gravity[0] and row['QA1'] == record.metrics['QA1']
    assert row['cand_QA1'] == 0.5 and math.isnan(row['cand_QA2'])
    assert math.isnan(row['QB3']) and row['cluster_label'] == 'ROBUST' and row['group_label'] == ''
    with pytest.raises(InputError):
        try_row(record, cluster_label='GREAT')


def test_csv_round_trip(tmp_path):
    records = [sample_try(i) for i in range(4)]
    rows = [try_row(r) for r in records]
    rows[0]['physics_success_rate'] = 0.5  # extra columns are kept after the contract ones
    path = write_tries_csv(rows, tmp_path / 'tries.csv')
    back = read_tries_csv(path)
    assert len(back) == 4 and list(back[0])[-1] == 'physics_success_rate'
    for a, b in zip(rows, back):
        for k in TRY_COLUMNS:
            x, y = a[k], b[k]
            assert (isinstance(x, float) and math.isnan(x) and math.isnan(y)) or x == y, k
    assert back[1]['force_closure'] is False and back[0]['orientation_id'] == 0


def test_read_rejects_missing_columns(tmp_path):
    (tmp_path / 't.csv').write_text('try_id,score\na,SUCCESS\n')
    with pytest.raises(InputError, match='missing column'):
        read_tries_csv(tmp_path / 't.csv')
    with pytest.raises(InputError):
        read_tries_csv(tmp_path / 'none.csv')
