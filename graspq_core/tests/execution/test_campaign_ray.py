"""Campaigns on the Ray engine: the same tries as the local engine, a killed worker costs nothing,
an interrupted driver resumes. One local Ray instance of 2 CPUs (conftest ``ray_instance``)."""

import csv
import json
import math
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

from graspq_core.bags import read_tries
from graspq_core.candidate_table import COLUMNS, candidate_row
from graspq_core.closure import close_candidate
from graspq_core.datasets_io import read_tries_csv
from graspq_core.execution.campaign import CampaignSpec, run_campaign
from graspq_core.execution.clusters import StopRule
from graspq_core.execution.handmade import top_down_candidate, upright_orientation


@pytest.fixture(scope='module')
def table(tmp_path_factory, scenes):
    """A candidates.csv with two top-down grasps of the upright box."""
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


def _spec(table, out, engine, tries='2-3', bag=True):
    path, orientation = table
    return CampaignSpec(object_spec={'name': 'box'}, hand='barrett', top=2,
                        candidates_path=str(path), orientation_ids=(orientation,),
                        variants=('light', 'heavy'), rule=StopRule.parse(tries),
                        out_dir=str(out), bag=str(out / 'bag') if bag else None, jobs=2,
                        engine=engine, record_stream=False)


def _rows(out):
    rows = sorted(read_tries_csv(str(out / 'tries.csv')), key=lambda r: r['try_id'])
    return [{k: ('nan' if isinstance(v, float) and math.isnan(v) else v) for k, v in r.items()}
            for r in rows]


@pytest.fixture(scope='module')
def local_run(table, tmp_path_factory):
    """The reference: the campaign on the local engine (2 worker processes)."""
    out = tmp_path_factory.mktemp('local')
    summary = run_campaign(_spec(table, out, 'local'), progress=False)
    return out, summary


def test_ray_campaign_writes_the_same_tries_as_the_local_engine(ray_instance, table, local_run,
                                                                tmp_path):
    local_out, local = local_run
    summary = run_campaign(_spec(table, tmp_path, 'ray'), progress=False)
    assert summary['clusters'] == local['clusters'] == 4
    assert summary['tries'] == local['tries'] and summary['scores'] == local['scores']
    assert _rows(tmp_path) == _rows(local_out)      # ids, scores, metrics, labels: every column
    in_bag = sorted((t.try_id, t.score) for t in read_tries(tmp_path / 'bag'))
    assert in_bag == sorted((t.try_id, t.score) for t in read_tries(local_out / 'bag'))
    engine = summary['engine']
    assert engine['engine'] == 'ray' and engine['workers'] == 2 and engine['tasks'] == 4
    assert engine['tries'] == summary['tries']
    assert sum(w['tries'] for w in engine['per_worker']) == summary['tries']
    assert 0 <= engine['overhead_share'] < 0.05


def test_ray_worker_killed_mid_campaign_loses_and_duplicates_nothing(ray_instance, table,
                                                                    local_run, tmp_path):
    from graspq_core.engine.ray import live_engines
    killed = []

    def kill_one_busy_worker():
        deadline = time.time() + 120
        path = tmp_path / 'tries.csv'
        while time.time() < deadline and not killed:
            rows = path.read_text().splitlines()[1:] if path.exists() else []
            engines = live_engines()
            if rows and engines:
                busy = [s['pid'] for s in engines[0]._slots
                        if s['alive'] and s['load'] and s['pid']]
                if busy:
                    os.kill(busy[0], signal.SIGKILL)    # a worker in the middle of a cluster
                    killed.append(busy[0])
                    return
            time.sleep(0.02)

    watcher = threading.Thread(target=kill_one_busy_worker, daemon=True)
    watcher.start()
    summary = run_campaign(_spec(table, tmp_path, 'ray'), progress=False)
    watcher.join(timeout=10)
    assert killed, 'no worker was killed'
    engine = summary['engine']
    assert engine['workers_lost'] == 1 and engine['retried'] >= 1
    rows = _rows(tmp_path)
    ids = [r['try_id'] for r in rows]
    assert len(ids) == len(set(ids))                       # no try twice in the table
    assert sorted(t.try_id for t in read_tries(tmp_path / 'bag')) == ids   # bag == table
    assert rows == _rows(local_run[0])                     # nothing lost: the same tries


def test_interrupted_ray_driver_resumes(ray_instance, table, tmp_path):
    path, orientation = table
    address = ray_instance.get_runtime_context().gcs_address
    command = [sys.executable, '-c', 'import sys; from graspq_core.cli import main; '
               'sys.exit(main(sys.argv[1:]))', 'execute', '--object', 'box', '--hand',
               'barrett', '--candidates', str(path), '--tries', '3-5', '--weights', 'light,heavy',
               '--orientation-ids', str(orientation), '--bag', str(tmp_path / 'bag'),
               '--jobs', '1', '--no-stream', '--engine', 'ray', '--address', address, '--json']
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    table_path = tmp_path / 'tries.csv'
    deadline = time.time() + 120
    while time.time() < deadline and process.poll() is None:
        if (tmp_path / 'bag' / 'metadata.yaml').exists() and table_path.exists() and \
                len(table_path.read_text().splitlines()) >= 4:
            break
        time.sleep(0.05)
    assert process.poll() is None, 'the campaign ended before it could be killed'
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    rows = read_tries_csv(str(table_path))
    assert len(rows) >= 3
    assert {t.try_id for t in read_tries(tmp_path / 'bag')} <= {r['try_id'] for r in rows}
    finished = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert finished.returncode == 0, finished.stderr[-2000:]
    summary = json.loads(finished.stdout)
    assert summary['clusters_skipped'] >= 1 and summary['engine']['engine'] == 'ray'
    final = read_tries_csv(str(table_path))
    assert len({r['try_id'] for r in final}) == len(final)          # no try twice
    assert {r['cluster_id'] for r in final} == {f'hand-made-{i}/o{orientation}/{v}'
                                                for i in range(2) for v in ('light', 'heavy')}
    assert {t.try_id for t in read_tries(tmp_path / 'bag')} <= {r['try_id'] for r in final}
