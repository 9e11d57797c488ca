"""``graspq hands``, ``graspq generate``, ``graspq render`` (small runs)."""

import argparse
import csv
import json

import numpy as np
import pytest

from graspq_core.cli import COMMAND_MODULES, generate, hands
from graspq_core.candidate_table import COLUMNS


def _run(argv):
    # only our groups: the full parser imports every group, some still being written
    parser = argparse.ArgumentParser(prog='graspq')
    sub = parser.add_subparsers(dest='command')
    hands.register(sub)
    generate.register(sub)
    args = parser.parse_args(argv)
    return args.func(args)


def test_registered():
    assert {'graspq_core.cli.hands', 'graspq_core.cli.generate'} <= set(COMMAND_MODULES)


def test_hands_list_json(capsys):
    assert _run(['hands', 'list', '--json']) == 0
    rows = json.loads(capsys.readouterr().out)
    by_name = {r['name']: r for r in rows}
    assert {'barrett', 'sdh', 'parallel_jaw'} <= set(by_name)
    assert by_name['barrett']['closing_rule'] == 'breakaway'
    assert by_name['barrett']['area_max'] > 0


@pytest.fixture(scope='module')
def table(tmp_path_factory):
    out = tmp_path_factory.mktemp('gen')
    return out


def test_generate_writes_the_table_and_resumes(table, capsys):
    argv = ['generate', '--object', 'lemon', '--hand', 'parallel_jaw', '--max', '6', '--jobs', '1',
            '--out', str(table), '--json']
    assert _run(argv) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary['generated'] == 6 and summary['closed'] == 6
    assert summary['in_collision'] + summary['no_contact'] + summary['with_contact'] == 6
    with open(table / 'candidates.csv', newline='') as f:
        reader = csv.DictReader(f)
        assert reader.fieldnames == COLUMNS
        rows = list(reader)
    assert len(rows) == 6
    for row in rows:
        contacts = json.loads(row['contacts'])
        assert int(row['n_contacts']) == len(contacts)
        q = np.array([float(row[k]) for k in ('pose_qx', 'pose_qy', 'pose_qz', 'pose_qw')])
        assert np.linalg.norm(q) == pytest.approx(1.0)
    assert _run(argv) == 0
    again = json.loads(capsys.readouterr().out)
    assert again['skipped'] == 6 and again['closed'] == 0


def test_generate_in_two_processes(tmp_path, capsys):
    argv = ['generate', '--object', 'lemon', '--hand', 'parallel_jaw', '--max', '4', '--jobs', '2',
            '--out', str(tmp_path), '--json']
    assert _run(argv) == 0
    assert json.loads(capsys.readouterr().out)['closed'] == 4


def test_render_writes_a_png_with_contacts(table, tmp_path, capsys):
    with open(table / 'candidates.csv', newline='') as f:
        row = next((r for r in csv.DictReader(f) if r['status'] == 'ok'), None)
    if row is None:
        pytest.skip('no candidate with contacts in the small table')
    out = tmp_path / 'grasp.png'
    assert _run(['render', '--object', 'lemon', '--hand', 'parallel_jaw', '--max', '6',
                 '--candidate', row['candidate_id'], '--out', str(out), '--width', '160',
                 '--height', '120', '--json']) == 0
    info = json.loads(capsys.readouterr().out)
    assert info['status'] == 'ok' and out.stat().st_size > 0
    import matplotlib.image as mpimg
    img = mpimg.imread(out)
    assert img.shape[:2] == (120, 160)
    red = (img[:, :, 0] > 0.7) & (img[:, :, 1] < 0.2) & (img[:, :, 2] < 0.2)
    assert red.any()  # contact markers


def test_render_unknown_candidate_is_an_input_error(tmp_path):
    from graspq_core.errors import InputError
    with pytest.raises(InputError, match='no candidate'):
        _run(['render', '--object', 'lemon', '--hand', 'parallel_jaw', '--max', '3',
              '--candidate', 'nope', '--out', str(tmp_path / 'x.png')])
