"""The engines: one interface (map, as_completed, submit, summary) for the local pool and Ray.

The Ray tests join one local Ray instance of 2 CPUs that the tests start themselves
(``ray_instance`` in conftest.py).
"""

import argparse
import os
import signal
import subprocess
import sys

import pytest

import engine_tasks
from graspq_core.engine import (EngineChoice, EngineUnavailable, LocalEngine,
                                add_engine_arguments, engine_choice, make_engine, summary_line)
from graspq_core.errors import InputError


# -- choosing an engine ----------------------------------------------------------------------
def test_engine_arguments_and_choice():
    parser = argparse.ArgumentParser()
    add_engine_arguments(parser)
    args = parser.parse_args([])
    assert (args.engine, args.address, args.jobs) == ('local', None, None)
    assert engine_choice(args) == EngineChoice('local', None)
    args = parser.parse_args(['--engine', 'ray', '--address', 'auto', '--jobs', '3'])
    assert engine_choice(args) == EngineChoice('ray', 'auto') and args.jobs == 3
    with pytest.raises(InputError, match='--address is for --engine ray'):
        engine_choice(parser.parse_args(['--address', 'head:6379']))
    with pytest.raises(InputError, match='unknown engine'):
        make_engine('spark')
    with pytest.raises(InputError, match='at least 1'):
        make_engine('local', 0)
    engine = make_engine(None, 8, limit=3)
    assert isinstance(engine, LocalEngine) and engine.jobs == 3


def test_every_fanning_command_takes_the_engine_flags():
    from graspq_core.cli import build_parser
    parser = build_parser()
    commands = [['execute', '--object', 'box', '--hand', 'barrett'],
                ['campaign', '--objects', 'box', '--hands', 'barrett', '--out', 'o'],
                ['physics', '--data', 'd'],
                ['generate', '--object', 'box', '--hand', 'barrett'],
                ['hands', 'benchmark', '--hands', 'barrett', '--objects', 'box', '--out', 'o'],
                ['hands', 'sweep', '--hand', 'barrett', '--param', 'a=1', '--objects', 'box',
                 '--out', 'o'],
                ['analyze', 'sensitivity', '--object', 'box', '--hand', 'barrett', '--out', 'o'],
                ['tables', 'build', '--object', 'box', '--hand', 'barrett']]
    for argv in commands:
        args = parser.parse_args(argv + ['--engine', 'ray', '--address', 'h:1', '--jobs', '2'])
        assert engine_choice(args) == EngineChoice('ray', 'h:1') and args.jobs == 2, argv


def test_local_engine_map_as_completed_and_summary():
    tasks = [(i, 0.0) for i in range(5)]
    with make_engine('local', 1, initializer=engine_tasks.init, initargs=(7,)) as engine:
        assert [r[0] for r in engine.map(engine_tasks.work, tasks)] == list(range(5))
        done = dict(engine.as_completed(engine_tasks.work, tasks, weight=lambda r: 2))
        assert sorted(done) == list(range(5)) and {v[1] for v in done.values()} == {7}
        assert {v[2] for v in done.values()} == {engine_tasks.STATE['inits']}  # init ran once
        summary = engine.summary('tries')
    assert summary['engine'] == 'local' and summary['tasks'] == 10 and summary['tries'] == 15
    assert summary['workers'] == 1 and len(summary['per_worker']) == 1
    assert summary['per_worker'][0]['tries'] == 15
    assert summary['overhead_per_task_s'] >= 0 and summary['tries_per_hour'] > 0
    assert 'engine local: 1 workers' in summary_line(summary, 'tries')


def test_ray_missing_or_unreachable_is_one_line_input_error(monkeypatch):
    from graspq_core.engine import ray as ray_engine
    monkeypatch.setitem(sys.modules, 'ray', None)      # import ray fails
    with pytest.raises(InputError, match=r"needs Ray: pip install 'graspq-core\[ray\]'"):
        ray_engine.connect('local')
    with pytest.raises(InputError, match='no Ray cluster at 127.0.0.1:1'):
        ray_engine._check_reachable('127.0.0.1:1', timeout=2)
    with pytest.raises(InputError, match='takes HOST:PORT'):
        ray_engine._check_reachable('nonsense')


def test_cli_reports_an_unreachable_cluster_in_one_line(tmp_path):
    out = subprocess.run(
        [sys.executable, '-c', 'import sys; from graspq_core.cli import main; '
         'sys.exit(main(sys.argv[1:]))', 'generate', '--object', 'box', '--hand', 'barrett',
         '--max', '5', '--out', str(tmp_path), '--engine', 'ray', '--address', '127.0.0.1:1'],
        capture_output=True, text=True, timeout=120)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert lines[-1].startswith('graspq generate: error: no Ray cluster at 127.0.0.1:1')


# -- the Ray engine --------------------------------------------------------------------------
def test_ray_engine_runs_tasks_on_actors_initialized_once(ray_instance):
    tasks = [(i, 0.05) for i in range(10)]
    with make_engine('ray', 2, initializer=engine_tasks.init, initargs=(5,)) as engine:
        ordered = list(engine.map(engine_tasks.work, tasks))
        assert [r[0] for r in ordered] == list(range(10))
        done = dict(engine.as_completed(engine_tasks.work, tasks))
        pids = set(engine.worker_pids())
        summary = engine.summary()
    assert sorted(done) == list(range(10))
    results = ordered + list(done.values())
    assert {r[1] for r in results} == {5}          # the initializer's value
    assert {r[2] for r in results} == {1}          # run once per actor
    assert {r[3] for r in results} <= pids and len(pids) == 2 and os.getpid() not in pids
    assert summary['engine'] == 'ray' and summary['workers'] == 2 and summary['tasks'] == 20
    assert summary['startup_s'] > 0 and summary['retried'] == 0
    assert sum(w['tasks'] for w in summary['per_worker']) == 20


def test_ray_engine_raises_the_task_error(ray_instance):
    with make_engine('ray', 1) as engine:
        with pytest.raises(InputError, match='task 1 is bad'):
            list(engine.map(engine_tasks.fail, [1, 2]))
        assert engine.submit(engine_tasks.work, (3, 0.0)).result(timeout=60)[0] == 3


def test_ray_engine_ships_hand_files_to_workers(ray_instance, tmp_path):
    import shutil

    from graspq_core.hands import load_hand
    folder = tmp_path / 'my_barrett'
    shutil.copytree(load_hand('barrett').urdf_path.parent, folder)
    hand = load_hand(str(folder))
    with make_engine('ray', 1, initializer=engine_tasks.init, initargs=(hand,)) as engine:
        engine.start()                      # the hand is in the object store from here on
        shutil.rmtree(folder)               # the driver's folder is gone: the hand travelled
        path, exists, pid = next(iter(engine.map(engine_tasks.hand_file, [None])))
    assert exists and pid != os.getpid() and 'shipped' in path and path.endswith('hand.urdf')


def test_ray_worker_killed_mid_task_is_replaced_and_its_tasks_run_once(ray_instance):
    tasks = [(i, 0.4) for i in range(8)]
    seen = []
    with make_engine('ray', 2, initializer=engine_tasks.init, initargs=(1,)) as engine:
        # both actors up before the first task: on a loaded machine the second one started after
        # the first result, and there was no other worker to kill
        engine.start(wait=True)
        for index, result in engine.as_completed(engine_tasks.work, tasks):
            seen.append(index)
            if len(seen) == 1:
                victim = next(p for p in engine.worker_pids() if p != result[3])
                os.kill(victim, signal.SIGKILL)       # busy with its first task
        summary = engine.summary()
        pids = engine.worker_pids()
    assert sorted(seen) == list(range(8))             # every task once
    assert summary['workers_lost'] == 1 and summary['retried'] >= 1
    assert victim not in pids and len(pids) == 2


def test_ray_engine_gives_up_on_a_task_that_kills_every_worker(ray_instance):
    engine = make_engine('ray', 1)
    engine.max_attempts = 2
    with engine, pytest.raises(EngineUnavailable, match='lost 2 Ray workers'):
        list(engine.map(os._exit, [3]))
