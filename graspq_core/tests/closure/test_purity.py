"""A closing is a function of its inputs alone (object, resting pose, hand, candidate, settings).

The reference (``purity_cases.py``, run in a new process) closes every case in a new world. The
tests close the same cases through this process's pooled worlds in random orders, mixed with the
other users of a closure world (resting-pose queries, the support filter that borrows a world's
hand), from two threads at once, on worker processes and on Ray, and compare bit for bit. Before
:meth:`World._restore` 10 to 16 of these closings differed from the reference in a random order:
a new resting pose settled while the parked fingers still followed the last closing's commands,
and contact manifolds of the last closing outlived the restore.
"""

import json
import os
import random
import subprocess
import sys
import threading

import pytest

from graspq_core.closure import closure_world
from graspq_core.engine import EngineChoice
from graspq_core.ranking import GraspPipeline
from graspq_core.types import Pose
from purity_cases import cases, digest

HERE = os.path.dirname(os.path.abspath(__file__))


def _same(got, expected):
    # JSON text: exact floats (repr), and NaN metrics compare equal to themselves
    return json.dumps(got) == json.dumps(expected)


@pytest.fixture(scope='module')
def reference(tmp_path_factory):
    path = tmp_path_factory.mktemp('purity') / 'reference.json'
    subprocess.run([sys.executable, os.path.join(HERE, 'purity_cases.py'), str(path)],
                   check=True, timeout=300)
    with open(path) as f:
        return json.load(f)


@pytest.fixture(scope='module')
def pipeline():
    return GraspPipeline(tables=False)


@pytest.fixture(scope='module')
def all_cases(pipeline):
    return cases(pipeline)


def _mismatches(got, reference):
    return [i for i, value in got.items() if not _same(value, reference[i])]


def test_the_reference_closes_most_cases_on_the_object(reference):
    statuses = [r[0] for r in reference]
    assert len(statuses) >= 40 and statuses.count('ok') >= 0.7 * len(statuses)


@pytest.mark.parametrize('seed', [1, 2])
def test_closings_in_any_order_and_history_are_those_of_a_new_process(reference, pipeline,
                                                                       all_cases, seed):
    rng = random.Random(seed)
    order = list(range(len(all_cases)))
    rng.shuffle(order)
    got = {}
    for i in order:
        object_id, hand, pose, candidate = all_cases[i]
        obj, model = pipeline.object(object_id), pipeline.hand(hand)
        if rng.random() < 0.3:
            # other users of a pooled world: a resting pose asked for, the support filter's
            # hand placed around the object
            other = rng.choice((0, 1))
            with closure_world(obj, model) as world:
                rest = Pose.from_matrix(world.resting_pose(other), 'world')
            pipeline.clear_of_support(obj, model, [candidate], rest)
        got[i] = digest(pipeline.evaluate(object_id, [candidate], orientation_id=pose)[0])
    assert _mismatches(got, reference) == []


def test_closings_from_two_threads_at_once_are_those_of_a_new_process(reference, pipeline,
                                                                      all_cases):
    order = list(range(len(all_cases)))
    random.Random(3).shuffle(order)
    got, errors = {}, []

    def work(indices):
        try:
            for i in indices:
                object_id, _, pose, candidate = all_cases[i]
                got[i] = digest(pipeline.evaluate(object_id, [candidate], orientation_id=pose)[0])
        except Exception as exc:  # noqa: BLE001 - reported by the assertion below
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(order[k::2],)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors and len(got) == len(all_cases)
    assert _mismatches(got, reference) == []


def _close_many(pipeline, all_cases, engine, keys, monkeypatch):
    from graspq_core import grasp_tables
    monkeypatch.setattr(grasp_tables, 'PARALLEL_MIN', 1)   # a pool even for a few candidates
    got = {}
    try:
        for object_id, hand in keys:
            for pose in (0, 1):
                picked = [i for i, (o, h, p, _) in enumerate(all_cases)
                          if (o, h, p) == (object_id, hand, pose)]
                results = grasp_tables.close_many(
                    pipeline.object(object_id), pipeline.hand(hand),
                    [all_cases[i][3] for i in picked], pose, jobs=2, engine=engine)
                got.update({i: digest(r) for i, r in zip(picked, results)})
    finally:
        grasp_tables.shutdown()
    return got


def test_closings_on_worker_processes_are_those_of_a_new_process(reference, pipeline, all_cases,
                                                                 monkeypatch):
    got = _close_many(pipeline, all_cases, None, [('bottle', 'barrett'), ('mug', 'sdh')],
                      monkeypatch)
    assert got and _mismatches(got, reference) == []


def test_closings_on_ray_are_those_of_a_new_process(ray_instance, reference, pipeline, all_cases,
                                                    monkeypatch):
    got = _close_many(pipeline, all_cases, EngineChoice('ray', 'auto'), [('bottle', 'sdh')],
                      monkeypatch)
    assert got and _mismatches(got, reference) == []
