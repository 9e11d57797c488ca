import csv
import json

import numpy as np
import pytest

from graspq_core.cli import main
from graspq_core.closure import close_candidate
from graspq_core.datasets_io import TRY_COLUMNS, read_tries_csv
from graspq_core.execution.campaign import CampaignSpec, quality, run_campaign, select
from graspq_core.execution.clusters import StopRule
from graspq_core.execution.handmade import top_down_candidate, upright_orientation
from graspq_core.candidate_table import COLUMNS, candidate_row


@pytest.fixture(scope='module')
def table(tmp_path_factory, scenes):
    """A candidates.csv with two top-down grasps of the upright box, closed by the closure."""
    scene = scenes('box')
    orientation = upright_orientation(scene.obj)
    path = tmp_path_factory.mktemp('cands') / 'candidates.csv'
    with open(path, 'w', newline='') as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        for i, standoff in enumerate((0.01, 0.03)):
            cand = top_down_candidate(scene.world, orientation, standoff=standoff,
                                      candidate_id=f'hand-made-{i}')
            writer.writerow(candidate_row(cand, close_candidate(scene.obj, 'barrett', cand,
                                                                orientation)))
    return path, orientation


def test_campaign_writes_table_and_bag_and_resumes(table, tmp_path):
    from graspq_core.bags import read_tries
    path, orientation = table
    spec = CampaignSpec(object_spec={'name': 'box'}, hand='barrett', top=2,
                        candidates_path=str(path), orientation_ids=(orientation,),
                        rule=StopRule.parse('1-2'), bag=str(tmp_path / 'bag'), jobs=1)
    summary = run_campaign(spec, progress=False)
    assert summary['candidates'] == 2 and summary['clusters'] == 2
    assert summary['tries'] == sum(summary['scores'].values()) >= 2
    assert summary['scores']['SUCCESS'] >= 1
    assert summary['sim_s'] > 5 and summary['sim_per_wall'] > 0
    rows = read_tries_csv(str(tmp_path / 'tries.csv'))
    assert len(rows) == summary['tries']
    assert list(rows[0]) == list(TRY_COLUMNS)
    assert {r['cluster_id'] for r in rows} == {f'hand-made-{i}/o{orientation}/light'
                                              for i in range(2)}
    assert all(r['group_label'] in ('ROBUST', 'FRAGILE', 'FUTILE') for r in rows)
    assert all(np.isfinite(r['cand_QA1']) for r in rows)
    tries = read_tries(tmp_path / 'bag')
    assert sorted(t.try_id for t in tries) == sorted(r['try_id'] for r in rows)
    again = run_campaign(spec, progress=False)
    assert again['clusters'] == 0 and again['clusters_skipped'] == 2 and again['tries'] == 0
    assert len(read_tries_csv(str(tmp_path / 'tries.csv'))) == len(rows)
    assert len(read_tries(tmp_path / 'bag')) == len(tries)


def test_selection_strategies():
    class C:
        def __init__(self, i):
            self.id = f'c{i}'

    entries = [(C(i), {}, {'QA1': i / 10, 'QB1': np.nan}) for i in range(10)]
    feasible = {f'c{i}': [0] for i in range(10) if i != 9}
    rng = np.random.default_rng(0)
    best = select(entries, feasible, 3, 'best', rng)
    assert [e[0].id for e in best] == ['c8', 'c7', 'c6']  # c9 is not feasible
    picked = select(entries, feasible, 3, 'stratified', rng)
    qualities = sorted(quality(e[2]) for e in picked)
    assert qualities[0] < 0.3 and 0.3 <= qualities[1] < 0.6 and qualities[2] >= 0.6
    random = select(entries, feasible, 4, 'random', rng)
    assert len({e[0].id for e in random}) == 4 and 'c9' not in {e[0].id for e in random}
    assert select(entries, {}, 3, 'best', rng) == []
    predicted = {f'c{i}': (i * 7) % 10 / 10 for i in range(10)}   # c3 0.1, c7 0.9, ...
    chosen = select(entries, feasible, 3, 'predicted', rng, predicted)
    assert [e[0].id for e in chosen] == ['c7', 'c4', 'c1']


def test_cli_execute_json_and_bad_input(table, tmp_path, capsys):
    path, orientation = table
    status = main(['execute', '--object', 'box', '--hand', 'barrett', '--candidates', str(path),
                   '--tries', '1', '--out', str(tmp_path), '--jobs', '1', '--no-stream',
                   '--set', json.dumps({'protocol': {'hold_time': 1.0}}),
                   '--orientations', str(orientation + 1), '--json'])
    out = capsys.readouterr().out
    assert status == 0
    summary = json.loads(out)
    assert summary['tries'] >= 1 and summary['bag'] is None
    assert (tmp_path / 'tries.csv').exists()
    assert main(['execute', '--object', 'box', '--hand', 'barrett', '--weights', 'medium',
                 '--out', str(tmp_path)]) == 2
    assert 'light and/or heavy' in capsys.readouterr().err
    assert main(['execute', '--object', 'box', '--hand', 'barrett', '--tries', '5-3',
                 '--out', str(tmp_path)]) == 2


def test_campaign_on_two_processes(table, tmp_path):
    path, orientation = table
    spec = CampaignSpec(object_spec={'name': 'box'}, hand='barrett', top=2,
                        candidates_path=str(path), orientation_ids=(orientation,),
                        variants=('light', 'heavy'), rule=StopRule.parse('1'),
                        out_dir=str(tmp_path), jobs=2, record_stream=False)
    summary = run_campaign(spec, progress=False)
    assert summary['clusters'] == 4 and summary['tries'] == 4
    rows = read_tries_csv(str(tmp_path / 'tries.csv'))
    assert {r['variant'] for r in rows} == {'light', 'heavy'}
    masses = {r['variant']: r['object_mass'] for r in rows}
    assert masses['heavy'] > masses['light']
    # one group per candidate, over both weights
    assert len({r['group_id'] for r in rows}) == 2


def test_killed_campaign_leaves_readable_outputs_and_resumes(table, tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    from graspq_core.bags import read_tries
    path, orientation = table
    command = [sys.executable, '-c', 'import sys; from graspq_core.cli import main; '
               'sys.exit(main(sys.argv[1:]))', 'execute', '--object', 'box', '--hand',
               'barrett', '--candidates', str(path), '--tries', '3-5', '--weights', 'light,heavy',
               '--orientation-ids', str(orientation), '--bag', str(tmp_path / 'bag'),
               '--jobs', '1', '--json']
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    table_path = tmp_path / 'tries.csv'
    deadline = time.time() + 120
    while time.time() < deadline and process.poll() is None:
        if (tmp_path / 'bag' / 'metadata.yaml').exists() and \
                len(table_path.read_text().splitlines()) >= 4:
            break
        time.sleep(0.05)
    assert process.poll() is None, 'the campaign ended before it could be killed'
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    rows = read_tries_csv(str(table_path))
    assert len(rows) >= 3
    in_bag = {t.try_id for t in read_tries(tmp_path / 'bag')}
    assert in_bag <= {r['try_id'] for r in rows}
    finished = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert finished.returncode == 0
    summary = json.loads(finished.stdout)
    assert summary['clusters_skipped'] >= 1
    final = read_tries_csv(str(table_path))
    assert len({r['try_id'] for r in final}) == len(final)  # no try twice
    assert {t.try_id for t in read_tries(tmp_path / 'bag')} <= {r['try_id'] for r in final}


def test_table_candidates_carry_their_resting_pose(table):
    from graspq_core.execution.campaign import candidates_from_table
    from graspq_core.hands import load_hand
    path, orientation = table
    entries = candidates_from_table(path, load_hand('barrett'))
    assert [e[0].orientation_id for e in entries] == [orientation, orientation]
    assert all(np.isfinite(e[1]['QA1']) for e in entries)


def test_a_campaign_that_executes_nothing_says_why(table, tmp_path):
    path, orientation = table
    far = {'table': {'center_xy': [1.9, 0.0]}, 'object': {'xy': [1.9, 0.0]}}  # out of reach
    spec = CampaignSpec(object_spec={'name': 'box'}, hand='barrett', top=2,
                        candidates_path=str(path), orientation_ids=(orientation,),
                        rule=StopRule.parse('1-2'), out_dir=str(tmp_path), jobs=1, config=far)
    summary = run_campaign(spec, progress=False)
    assert summary['tries'] == 0 and summary['clusters'] == 0
    # both candidates closed, then both failed step 3 under their one orientation
    assert summary['candidates_total'] == summary['candidates_closed'] == 2
    assert summary['dropped'] == {'ik_failed': 2, 'infeasible': 2}
