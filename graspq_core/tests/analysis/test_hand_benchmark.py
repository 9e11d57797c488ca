"""Hand benchmark end to end: tables, counts, statistics, GSI_N, class shares, report."""

import json
import os

import numpy as np
import pandas as pd
import pytest

from graspq_core.analysis.hand_benchmark import benchmark_hands, write_benchmark_report
from graspq_core.cli import main
from graspq_core.errors import InputError
from graspq_core.learning import default_model_path


def test_two_hands_one_object_end_to_end(tmp_path, tiny_model):
    # enough references and variations that some survive the force-closure filter
    result = benchmark_hands(['sah', 'barrett'], ['jar'], tmp_path, candidates=16, jobs=1,
                             model=tiny_model, sensitivity_references=2,
                             sensitivity_variations=6, progress=False)
    summary = result.summary
    assert list(summary.index) == ['sah', 'barrett']
    for hand, row in summary.iterrows():
        table = pd.read_csv(tmp_path / 'tables' / hand / 'jar' / 'candidates.csv')
        assert row['candidates'] == len(table) > 0
        assert row['with_contact'] == int((table['status'] == 'ok').sum())
        assert row['in_collision'] + row['no_contact'] + row['with_contact'] == len(table)
        assert 0 <= row['force_closure'] <= row['with_contact']
        if row['with_contact']:
            assert row['robust'] + row['fragile'] + row['futile'] == pytest.approx(1.0)
    assert set(result.grasps['predicted']) <= {'ROBUST', 'FRAGILE', 'FUTILE'}
    assert len(result.grasps) == summary['with_contact'].sum()
    assert set(result.statistics) == {'QA1', 'QB1', 'QB2', 'QB3', 'QC2', 'QD1', 'QD2'}
    assert result.statistics['QA1'].loc['barrett', 'n'] > 0
    assert result.gsi_n.shape == (2, 7)
    assert np.isfinite(result.gsi_n.to_numpy()).any()

    out = write_benchmark_report(result, tmp_path / 'report')
    text = (tmp_path / 'report' / 'report.md').read_text()
    for name in ('class_shares.png', 'metric_boxes.png', 'comparison.csv', 'gsi_by_hand.csv'):
        assert (tmp_path / 'report' / name).stat().st_size > 0
        assert name in text
    assert out['summary'][0]['hand'] == 'sah'
    comparison = pd.read_csv(tmp_path / 'report' / 'comparison.csv', index_col=0)
    assert comparison.loc['barrett', 'with_contact'] == summary.loc['barrett', 'with_contact']


def test_cli_benchmark_json_reuses_the_tables(tmp_path, tiny_model, capsys):
    args = ['hands', 'benchmark', '--hands', 'parallel_jaw', '--objects', 'box', '--out',
            str(tmp_path), '--candidates', '6', '--jobs', '1', '--model', tiny_model,
            '--sensitivity-references', '0', '--json']
    assert main(args) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['summary'][0]['hand'] == 'parallel_jaw'
    assert os.path.isfile(doc['report'])
    # a second run finds the rows in the (resumable) table and closes nothing new
    assert main(args) == 0
    again = json.loads(capsys.readouterr().out)
    assert again['summary'][0]['candidates'] == doc['summary'][0]['candidates']


def test_bad_inputs_are_one_line_errors(tmp_path, tiny_model, capsys):
    assert main(['hands', 'benchmark', '--hands', 'sah', '--objects', 'lemon', '--out',
                 str(tmp_path), '--model', str(tmp_path / 'nope')]) == 2
    assert 'no such model directory' in capsys.readouterr().err
    assert main(['hands', 'benchmark', '--hands', 'no_hand', '--objects', 'lemon', '--out',
                 str(tmp_path), '--model', tiny_model]) == 2
    assert 'unknown hand' in capsys.readouterr().err
    if not os.path.isdir(default_model_path()):
        with pytest.raises(InputError, match='no default success model'):
            benchmark_hands(['sah'], ['lemon'], tmp_path, candidates=2, progress=False)
