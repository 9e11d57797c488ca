"""End-to-end runs of ``graspq analyze ...`` on small synthetic data."""

import json
import sys
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from graspq_core.analysis.runners import write_sensitivity_report
from graspq_core.analysis.sensitivity import run_sensitivity
from graspq_core.analysis.threshold_files import read_threshold_file
from graspq_core.cli import main
from graspq_core.metrics.normalization import Normalizer
from graspq_core.types import Pose


def test_variability_command(metric_dir, tmp_path, capsys):
    out = tmp_path / 'var'
    rc = main(['analyze', 'variability', '--data', str(metric_dir), '--out', str(out), '--json',
               '--fit-samples', '300'])
    assert rc == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary['n_grasps'] == 490
    assert summary['groups'] == ['barrett', 'sdh']
    report = (out / 'report.md').read_text()
    for name in ('QA1', 'QD2'):
        assert (out / f'hist_{name}.png').stat().st_size > 1000
        assert f'hist_{name}.png' in report
    stats = pd.read_csv(out / 'statistics.csv', index_col=0)
    frame = pd.concat([pd.read_csv(metric_dir / 'candidates.csv').query("status == 'ok'"),
                       pd.read_csv(metric_dir / 'tries.csv')])
    assert stats.loc['QB2', 'n'] == frame['QB2'].notna().sum()
    assert stats.loc['QA2', 'p90'] == pytest.approx(np.nanpercentile(frame['QA2'], 90))
    # the threshold files load into the metrics' normaliser
    norm = Normalizer.from_file(out / 'thresholds_percentiles.json')
    assert norm.t_min_[0] == pytest.approx(stats.loc['QA1', 'p10'])
    ranges, medians, _ = read_threshold_file(out / 'thresholds_percentiles.json')
    assert medians['QB1'] == pytest.approx(stats.loc['QB1', 'median'])
    assert set(summary['threshold_files']) == {'range', 'mean_std', 'percentiles'}
    grades = pd.read_csv(out / 'grades.csv', index_col=0)
    assert grades.loc['QA1', 't50'] == pytest.approx(norm.t50_[0])
    fits = pd.read_csv(out / 'fits.csv')
    assert set(fits['metric']) == set(stats.index)
    assert (out / 'statistics_by_hand.csv').exists()


def test_correlation_command(metric_dir, tmp_path, capsys):
    out = tmp_path / 'cor'
    rc = main(['analyze', 'correlation', '--data', str(metric_dir), '--out', str(out), '--json'])
    assert rc == 0
    summary = json.loads(capsys.readouterr().out)
    # QA3 is a monotone function of QA1 in the synthetic data
    assert ['QA1', 'QA3'] in summary['groups']
    assert summary['independent_set'] == ['QA1', 'QA2', 'QB1', 'QB2', 'QB3', 'QC1', 'QC2',
                                          'QD1', 'QD2']
    assert summary['matrices']['spearman']['QA1']['QA3'] == pytest.approx(1.0)
    assert (out / 'spearman.png').exists() and (out / 'pearson.csv').exists()
    assert json.loads((out / 'groups.json').read_text())['cut'] == 0.7
    assert 'QA1, QA3' in (out / 'report.md').read_text()


def test_bad_data_directory_is_a_one_line_error(tmp_path, capsys):
    rc = main(['analyze', 'correlation', '--data', str(tmp_path / 'none'), '--out',
               str(tmp_path / 'o')])
    assert rc == 2
    err = capsys.readouterr().err
    assert 'does not exist' in err and 'Traceback' not in err


def test_sensitivity_reports_missing_closure(monkeypatch, tmp_path, capsys):
    monkeypatch.setitem(sys.modules, 'graspq_core.candidates', None)
    rc = main(['analyze', 'sensitivity', '--object', 'bottle', '--hand', 'barrett', '--out',
               str(tmp_path / 's')])
    assert rc == 2
    assert 'closure is unavailable' in capsys.readouterr().err


@dataclass
class ToyCandidate:
    id: str
    pose: Pose
    object_id: str
    hand: str


def toy_close(obj, hand, candidate):
    x, y, _ = candidate.pose.position
    return SimpleNamespace(status='ok', metrics=SimpleNamespace(
        raw={'QA1': 0.3, 'QB1': 0.5 + 5 * x, 'QD1': 0.4 + 5 * y}, force_closure=True))


def test_sensitivity_report_from_a_stand_in_run(tmp_path):
    refs = [ToyCandidate(f'r{j}', Pose(np.zeros(3), np.array([0, 0, 0, 1.0]), 'object'),
                         'box', hand) for j, hand in enumerate(['a', 'a', 'b'])]
    run = run_sensitivity('box', None, refs, n=10, seed=1, close=toy_close,
                          metric_names=('QA1', 'QB1', 'QD1'), progress=False)
    ranges = {'QA1': (0.0, 1.0), 'QB1': (0.2, 0.8), 'QD1': (0.0, 1.0)}
    summary = write_sensitivity_report(run, tmp_path / 'sens', ranges)
    assert summary['gsi_n']['QA1'] == 0.0
    assert summary['gsi_n']['QB1'] > summary['gsi_n']['QD1'] > 0   # same spread, smaller range
    assert set(summary['gsi_n_by_hand']) == {'a', 'b'}
    table = pd.read_csv(tmp_path / 'sens' / 'variations.csv')
    assert len(table) == 3 + 30
    for png in ('change_vs_distance.png', 'gsi_split.png', 'counts.png'):
        assert (tmp_path / 'sens' / png).stat().st_size > 1000
    json.dumps(summary, allow_nan=False)


def test_sensitivity_command_with_pybullet(tmp_path, capsys):
    out = tmp_path / 'sens'
    rc = main(['analyze', 'sensitivity', '--object', 'bottle', '--hand', 'barrett', '--out',
               str(out), '--references', '1', '--variations', '6', '--candidates', '40',
               '--jobs', '1', '--json'])
    assert rc == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary['n_references'] == 1 and summary['n_variations'] == 6
    assert summary['n_valid'] + sum(summary['discarded'].values()) == 6
    assert (out / 'report.md').exists()
