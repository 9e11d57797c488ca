"""Offline relabelling: recorded contacts + forward kinematics reproduce the recorded metrics."""

import hashlib
import math
import os

import numpy as np
import pytest

from graspq_core.bags import BagWriter, read_tries
from graspq_core.errors import InputError
from graspq_core.execution.arm import ArmKinematics
from graspq_core.execution.handmade import top_down_candidate
from graspq_core.execution.protocol import run_try
from graspq_core.simulation.world import World
from graspq_core.objects import load_object
from graspq_core.relabel import recompute_metrics, relabel_bag


@pytest.fixture(scope='module')
def executed(tmp_path_factory):
    """Three real tries of a top-down Barrett grasp on the light box, in a bag."""
    world = World.create(load_object('box', variant='light'), 'barrett')
    kin = ArmKinematics(world.urdf_path, world.cfg.arm)
    rng = np.random.default_rng(4)
    try:
        candidate = top_down_candidate(world, candidate_id='td')
        records = [run_try(world, kin, candidate, 0, rng, i, record_stream=False).record
                   for i in range(3)]
    finally:
        world.close()
    bag = tmp_path_factory.mktemp('relabel') / 'bag'
    with BagWriter(bag) as writer:
        for r in records:
            writer.write_try(r)
    return records, str(bag)


def _same(a, b):
    return (math.isnan(a) and math.isnan(b)) or math.isclose(a, b, rel_tol=1e-7, abs_tol=1e-10)


def test_recomputed_metrics_equal_the_recorded_ones(executed):
    records, _ = executed
    touched = [r for r in records if r.contacts]
    assert touched, 'the top-down grasp should touch the box'
    for r in touched:
        again = recompute_metrics(r, friction=0.4)
        for name, value in r.metrics.items():
            assert _same(value, again.metrics[name]), (name, value, again.metrics[name])
        assert again.force_closure == r.force_closure
        assert math.isfinite(again.metrics['QD1'])  # the joint geometry was rebuilt


def test_more_friction_never_shrinks_the_wrench_space(executed):
    records, _ = executed
    r = next(r for r in records if len(r.contacts) >= 2)
    low, high = recompute_metrics(r, friction=0.2), recompute_metrics(r, friction=0.9)
    assert high.metrics['QC1'] >= low.metrics['QC1']
    assert high.metrics['QA1'] == pytest.approx(low.metrics['QA1'])  # G ignores friction
    with pytest.raises(InputError, match='friction'):
        recompute_metrics(r, friction=0.0)


def test_relabel_bag_writes_a_new_bag_and_leaves_the_input(executed, tmp_path):
    records, bag = executed

    def tree(path):
        h = hashlib.sha256()
        for root, _, files in sorted(os.walk(path)):
            for name in sorted(files):
                h.update(open(os.path.join(root, name), 'rb').read())
        return h.hexdigest()

    before = tree(bag)
    summary = relabel_bag(bag, str(tmp_path / 'out'), friction=0.6, progress=False)
    assert tree(bag) == before
    assert summary['tries'] == len(records) == len(read_tries(str(tmp_path / 'out')))
    assert summary['clusters'] == 1 and summary['groups'] == 1
    assert os.path.isfile(summary['table'])
    with pytest.raises(InputError, match='already exists'):
        relabel_bag(bag, str(tmp_path / 'out'))
    with pytest.raises(InputError, match='differ'):
        relabel_bag(bag, bag)


def test_relabelling_from_threads_taking_turns_keeps_one_client(executed):
    # the metric evaluator relabels each executed try on whichever executor thread is free; a
    # client per thread cost ~20 MiB per thread
    import threading

    import pybullet as pb
    records, _ = executed
    r = next(r for r in records if r.contacts)
    recompute_metrics(r, friction=0.4)
    before = {c for c in range(1024) if pb.isConnected(c)}
    counted = sum(pb.getNumBodies(physicsClientId=c) for c in before)
    for _ in range(2):
        for _ in range(4):
            t = threading.Thread(target=recompute_metrics, args=(r,), kwargs={'friction': 0.4})
            t.start()
            t.join()
    assert {c for c in range(1024) if pb.isConnected(c)} == before
    assert sum(pb.getNumBodies(physicsClientId=c) for c in before) == counted
