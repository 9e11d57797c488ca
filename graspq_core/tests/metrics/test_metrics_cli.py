"""The ``graspq metrics`` / ``graspq thresholds`` contract, through the real entry point."""

import io
import json

import numpy as np
import pandas as pd
import pytest

from graspq_core.cli import main
from graspq_core.metrics import METRIC_NAMES

GRASP = {
    'contacts': [
        {'point': [0.0, 0.04, 0.0], 'normal': [0.0, -1.0, 0.0], 'joints': [0, 1]},
        {'point': [-0.034641, -0.02, 0.0], 'normal': [0.866025, 0.5, 0.0], 'joints': [0, 2]},
        {'point': [0.034641, -0.02, 0.0], 'normal': [-0.866025, 0.5, 0.0], 'joints': [0, 3]},
    ],
    'object': {'center': [0.0, 0.0, 0.0], 'distance_max': 0.06},
    'hand': {
        'joints': [{'type': 'prismatic', 'origin': [0, 0, -0.1], 'axis': [0, 0, 1],
                    'position': 0.02, 'lower': 0.0, 'upper': 0.05}]
                  + [{'type': 'revolute', 'origin': [x, y, -0.05], 'axis': [1, 0, 0],
                      'position': 0.5, 'lower': 0.0, 'upper': 1.5}
                     for x, y in ((0, 0.03), (-0.026, -0.015), (0.026, -0.015))],
        'area_max': 0.01, 'volume_max': 2.0},
    'friction': 0.4, 'cone_edges': 8,
}


def run(argv, capsys, monkeypatch, stdin=None):
    if stdin is not None:
        monkeypatch.setattr('sys.stdin', io.StringIO(stdin))
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_one_grasp_from_a_file(tmp_path, capsys, monkeypatch):
    path = tmp_path / 'g.json'
    path.write_text(json.dumps(GRASP))
    code, out, err = run(['metrics', '--input', str(path)], capsys, monkeypatch)
    assert code == 0
    doc = json.loads(out)
    assert set(doc) == set(METRIC_NAMES) | {'force_closure', 'normalized', 'grade'}
    assert set(doc['normalized']) == set(doc['grade']) == set(METRIC_NAMES)
    assert doc['force_closure'] is True
    assert doc['QB3'] == pytest.approx(1.0, abs=1e-5)
    assert all(isinstance(doc[name], float) for name in METRIC_NAMES)
    assert doc['grade']['QB3'] == 'great'


def test_absent_parts_give_null(capsys, monkeypatch):
    grasp = {'contacts': [{k: v for k, v in c.items() if k != 'joints'}
                          for c in GRASP['contacts']][:2],
             'object': GRASP['object']}
    code, out, _ = run(['metrics', '--input', '-'], capsys, monkeypatch, json.dumps(grasp))
    doc = json.loads(out)
    assert code == 0
    for name in ('QB2', 'QB3', 'QC2', 'QD1', 'QD2'):
        assert doc[name] is None and doc['normalized'][name] is None
        assert doc['grade'][name] is None
    assert doc['QC1'] == 0.0 and doc['force_closure'] is False


def test_hand_without_contact_joints_has_qd1_only(capsys, monkeypatch):
    grasp = dict(GRASP, contacts=[{k: v for k, v in c.items() if k != 'joints'}
                                  for c in GRASP['contacts']])
    _, out, _ = run(['metrics'], capsys, monkeypatch, json.dumps(grasp))
    doc = json.loads(out)
    assert doc['QD1'] is not None and doc['QD2'] is None


def test_batch_with_one_bad_entry(capsys, monkeypatch):
    bad = json.loads(json.dumps(GRASP))
    bad['contacts'][1]['normal'] = [0, 0, 0]
    code, out, _ = run(['metrics', '--jobs', '1'], capsys, monkeypatch,
                       json.dumps([GRASP, bad, GRASP]))
    assert code == 0
    docs = json.loads(out)
    assert len(docs) == 3
    assert docs[1] == {'error': 'contacts[1].normal has zero length'}
    assert docs[0] == docs[2] and 'error' not in docs[0]


@pytest.mark.parametrize('text, message', [
    ('{"contacts": [', 'not JSON'),
    ('42', 'JSON object'),
    (json.dumps(dict(GRASP, object={'center': [0, 0, 0], 'distance_max': -1})), 'distance_max'),
    (json.dumps(dict(GRASP, contacts=[{'point': [0, 0, 'x'], 'normal': [1, 0, 0]}])), 'point'),
    (json.dumps(dict(GRASP, contacts=[{'point': [0, 0, 1], 'normal': [0, 0, 0]}])), 'zero'),
    (json.dumps(dict(GRASP, friction='NaN')), 'friction'),
])
def test_malformed_input_exits_non_zero_with_one_line(text, message, capsys, monkeypatch):
    code, out, err = run(['metrics'], capsys, monkeypatch, text)
    assert code != 0 and out == ''
    assert err.count('\n') == 1 and err.startswith('graspq metrics: error:') and message in err


def test_missing_file(tmp_path, capsys, monkeypatch):
    code, _, err = run(['metrics', '--input', str(tmp_path / 'nope.json')], capsys, monkeypatch)
    assert code == 2 and 'cannot read' in err


def test_derived_thresholds_are_used_by_metrics(tmp_path, capsys, monkeypatch):
    table = tmp_path / 'values.csv'
    rng = np.random.default_rng(0)
    pd.DataFrame({name: rng.uniform(0, 1, 50) for name in METRIC_NAMES}
                 | {'object_id': ['x'] * 50}).to_csv(table, index=False)
    out_path = tmp_path / 'th.json'
    code, out, err = run(['thresholds', 'derive', str(table), '--method', 'range', '-o',
                          str(out_path)], capsys, monkeypatch)
    assert code == 0 and out == ''
    doc = json.loads(out_path.read_text())
    assert doc['method'] == 'range' and set(doc['metrics']) == set(METRIC_NAMES)
    grasp = tmp_path / 'g.json'
    grasp.write_text(json.dumps(GRASP))
    _, out, _ = run(['metrics', '--input', str(grasp), '--thresholds', str(out_path)],
                    capsys, monkeypatch)
    res = json.loads(out)
    qa1 = doc['metrics']['QA1']
    assert res['normalized']['QA1'] == pytest.approx(
        (res['QA1'] - qa1['t_min']) / (qa1['t_max'] - qa1['t_min']))


def test_thresholds_show_and_derive_to_stdout(tmp_path, capsys, monkeypatch):
    code, out, _ = run(['thresholds', 'show'], capsys, monkeypatch)
    assert code == 0 and 'QA1' in out and '0.0398' in out
    code, out, _ = run(['thresholds', 'show', '--json'], capsys, monkeypatch)
    assert json.loads(out)['metrics']['QC2']['t_max'] == 0.0499
    code, out, err = run(['thresholds', 'derive', '-', '--low', '5', '--high', '95'],
                         capsys, monkeypatch, 'QA1,QB1\n1,2\n2,3\n3,5\n')
    doc = json.loads(out)
    assert code == 0 and doc['low'] == 5 and set(doc['metrics']) == {'QA1', 'QB1'}
    assert 'QA2 skipped' in err
    code, _, err = run(['thresholds', 'derive', '-'], capsys, monkeypatch, 'a,b\n1,2\n')
    assert code == 2 and 'no metric column' in err
