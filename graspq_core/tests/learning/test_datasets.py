import os

import numpy as np
import pandas as pd
import pytest

from graspq_core.errors import InputError
from graspq_core.learning import datasets
from graspq_core.labels import table_labels
from graspq_core.learning.synthetic import synthetic_campaign


def test_synthetic_campaign_has_contract_columns_and_structure():
    table = synthetic_campaign(n_objects=2, hands=('barrett',), candidates_per_object=3,
                               orientations=2, seed=0)
    for column in ('try_id', 'cluster_id', 'group_id', 'candidate_id', 'object_id', 'hand',
                   'variant', 'object_mass', 'object_volume', 'orientation_id', 'gravity_x',
                   'gravity_y', 'gravity_z', 'try_index', 'score', 'reason', 'last_step',
                   'lift_height', 'hold_time', 'QA1', 'QD2', 'QA1_n', 'QD2_n', 'force_closure',
                   'cand_QA1', 'cand_QD2', 'cluster_label', 'group_label'):
        assert column in table.columns
    sizes = table.groupby('cluster_id').size()
    assert sizes.min() >= 3 and sizes.max() <= 5
    assert table['reason'].str.startswith('synthetic').all()
    g = table[['gravity_x', 'gravity_y', 'gravity_z']].to_numpy()
    assert np.allclose(np.linalg.norm(g, axis=1), 1.0)
    # a cluster = candidate + orientation + variant
    assert table.groupby('cluster_id')[['candidate_id', 'orientation_id', 'variant']].nunique() \
        .max().max() == 1


def test_load_tries_drops_unknown_and_marks_synthetic(syn_dirs):
    raw = pd.read_csv(f'{syn_dirs[0]}/tries.csv')
    table = datasets.load_tries(syn_dirs[0])
    assert (raw['score'] == 'UNKNOWN').any()
    assert len(table) == (raw['score'] != 'UNKNOWN').sum()
    assert set(table['score']) == {'SUCCESS', 'FAIL'}
    assert table['synthetic'].all()


def test_load_several_dirs_keeps_groups_apart(syn_dirs):
    table = datasets.load_tries(list(syn_dirs))
    a = datasets.load_tries(syn_dirs[0])
    b = datasets.load_tries(syn_dirs[1])
    assert len(table) == len(a) + len(b)
    assert table['group_id'].nunique() == a['group_id'].nunique() + b['group_id'].nunique()


def test_a_compressed_dataset_reads_the_same(syn_dirs, tmp_path):
    import gzip
    import shutil
    with open(os.path.join(syn_dirs[0], 'tries.csv'), 'rb') as f, \
            gzip.open(tmp_path / 'tries.csv.gz', 'wb') as g:
        shutil.copyfileobj(f, g)
    a = datasets.load_tries(syn_dirs[0]).drop(columns=['dataset', 'synthetic'])
    b = datasets.load_tries(str(tmp_path)).drop(columns=['dataset', 'synthetic'])
    pd.testing.assert_frame_equal(a, b)


def test_load_errors(tmp_path):
    with pytest.raises(InputError, match='no tries.csv'):
        datasets.load_tries(str(tmp_path))
    (tmp_path / 'tries.csv').write_text('try_id,score\nx,SUCCESS\n')
    with pytest.raises(InputError, match='missing columns'):
        datasets.load_tries(str(tmp_path))
    table = synthetic_campaign(n_objects=1, candidates_per_object=1, seed=0)
    table.loc[0, 'score'] = 'MAYBE'
    table.to_csv(tmp_path / 'tries.csv', index=False)
    with pytest.raises(InputError, match='SUCCESS, FAIL or UNKNOWN'):
        datasets.load_tries(str(tmp_path))


def test_signals_dimensions(syn_table):
    dims = {name: datasets.feature_matrix(syn_table, name).shape[1] for name in datasets.SIGNALS}
    assert dims == {'QM': 7, 'QMO': 9, 'QMG': 10, 'QMOG': 12, 'QFOG': 16, 'QFOGC': 26}
    X = datasets.feature_matrix(syn_table, 'QM', source='candidate')
    assert np.allclose(X[:, 0], syn_table['cand_QA1'])
    with pytest.raises(InputError):
        datasets.feature_matrix(syn_table, 'QX')


def test_candidate_force_closure_comes_from_the_candidate_qc1(syn_table):
    X = datasets.feature_matrix(syn_table, 'QFOG', source='candidate')
    fc = datasets.feature_names('QFOG').index('force_closure')
    assert np.array_equal(X[:, fc], (syn_table['cand_QC1'] > 0).astype(float))
    try_fc = datasets.feature_matrix(syn_table, 'QFOG', source='try')[:, fc]
    assert np.array_equal(try_fc, syn_table['force_closure'].astype(float))


def test_nan_metrics_are_kept(syn_table):
    table = syn_table.copy()
    table.loc[:10, 'QD2'] = np.nan
    prepared = datasets.prepare(table)
    assert np.isnan(datasets.feature_matrix(prepared, 'QM')[:11, 6]).all()


def test_average_grasps_majority_and_tie():
    table = synthetic_campaign(n_objects=1, hands=('barrett',), candidates_per_object=1,
                               orientations=1, variants=('light',), tries=(4, 4),
                               unknown_rate=0.0, seed=0)
    table['score'] = ['SUCCESS', 'FAIL', 'SUCCESS', 'FAIL']  # a 2-2 tie
    ss = datasets.average_grasps(table)
    assert len(ss) == 1 and ss['score'][0] == 'FAIL' and ss['n_tries'][0] == 4
    assert ss['QA1'][0] == pytest.approx(table['QA1'].mean())
    table['score'] = ['SUCCESS', 'FAIL', 'SUCCESS', 'SUCCESS']
    assert datasets.average_grasps(table)['score'][0] == 'SUCCESS'


def test_ss_one_row_per_cluster(syn_table):
    ss = datasets.view(syn_table, 'SS')
    assert len(ss) == syn_table['cluster_id'].nunique()
    assert ss['cluster_id'].is_unique


def test_gravity_set_and_one_gravity_sets():
    table = synthetic_campaign(n_objects=2, candidates_per_object=3, orientations=2, seed=5)
    # candidate 0 of object 0 loses its second orientation: it must leave GS
    lone = table['candidate_id'].iloc[0]
    table = table[~((table['candidate_id'] == lone) & (table['orientation_id'] == 1))]
    gs = datasets.view(table, 'GS')
    assert lone not in set(gs['candidate_id'])
    assert len(gs) > 0
    keys = gs.groupby('candidate_id')[['gravity_x', 'gravity_y', 'gravity_z']].nunique().max(axis=1)
    assert (keys >= 1).all()
    ogs = datasets.view(table, 'OGS')
    assert 'OGS-Z' in ogs
    assert sum(len(v) for v in ogs.values()) == len(datasets.prepare(table))
    assert (ogs['OGS-Z']['gravity_z'] == -1).all()


def test_gravity_name():
    assert datasets.gravity_name((0, 0, -1)) == 'OGS-Z'
    assert datasets.gravity_name((0.7, -0.7, 0)) == 'OGSX-Y'


def test_labels_recomputed_after_filtering(syn_table):
    fragile = syn_table[syn_table['group_label'] == 'FRAGILE']
    group = fragile['group_id'].iloc[0]
    only_success = syn_table[(syn_table['group_id'] == group) & (syn_table['score'] == 'SUCCESS')]
    assert set(datasets.prepare(only_success)['group_label']) == {'ROBUST'}
    assert table_labels(syn_table).tolist() == syn_table['group_label'].tolist()


def test_summary(syn_table):
    s = datasets.summary(syn_table)
    assert s['n'] == len(syn_table)
    assert sum(s['group_labels'].values()) == s['n_groups'] == syn_table['group_id'].nunique()
    assert len(s['objects']) == 6 and s['hands'] == ['barrett', 'sdh']


def test_synthetic_table_round_trips_through_the_shared_writer(tmp_path):
    from graspq_core.datasets_io import TRY_COLUMNS, write_tries_csv
    table = synthetic_campaign(n_objects=2, candidates_per_object=2, seed=9)
    assert set(TRY_COLUMNS) <= set(table.columns)   # the candidate extras as NaN
    table.loc[0, 'QD2'] = np.nan  # written as an empty cell
    path = write_tries_csv(table.to_dict('records'), tmp_path / 'tries.csv')
    loaded = datasets.load_tries(str(path))
    assert len(loaded) == (table['score'] != 'UNKNOWN').sum()
    scored = table[table['score'] != 'UNKNOWN'].reset_index(drop=True)
    assert np.allclose(loaded['QA1'], scored['QA1'])
    assert loaded['group_label'].tolist() == scored['group_label'].tolist()
