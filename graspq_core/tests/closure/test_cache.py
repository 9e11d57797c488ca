"""The closure cache: a key of every input a closing reads, closures handed out again bit for bit,
the metrics evaluated once, and one cache for the evaluator's path and the grasp tables."""

import json
from dataclasses import replace

import numpy as np
import pytest

from graspq_core import grasp_tables, ranking
from graspq_core.candidates import CandidateParams
from graspq_core.closure import close_candidate
from graspq_core.closure.cache import CLOSURES, ClosureCache, closure_key
from graspq_core.hands import load_hand
from graspq_core.objects import load_object
from graspq_core.ranking import GraspPipeline
from graspq_core.types import Pose
from purity_cases import digest


@pytest.fixture(autouse=True)
def _fresh(tmp_path, monkeypatch):
    monkeypatch.setenv('GRASPQ_CACHE', str(tmp_path / 'cache'))
    CLOSURES.clear()
    grasp_tables.forget_tables()
    yield
    CLOSURES.clear()
    grasp_tables.forget_tables()


@pytest.fixture(scope='module')
def setting():
    pipeline = GraspPipeline()
    candidates = pipeline.generate('box', 'barrett', 12, seed=1)
    return pipeline, candidates


def test_the_key_follows_what_the_closure_reads_and_nothing_else(setting):
    pipeline, candidates = setting
    box, hand = pipeline.object('box'), pipeline.hand('barrett')
    c = candidates[0]
    key = closure_key(box, hand, c, 0)
    # the id and the ray's fields the closure does not read are not part of it
    assert closure_key(box, hand, replace(c, id='another', approach={**c.approach, 'alpha': 9.0}),
                       0) == key
    moved = Pose(c.pose.position + [1e-9, 0, 0], c.pose.quaternion, c.pose.frame_id)
    others = [closure_key(box, hand, c, 1),
              closure_key(load_object('box', variant='heavy'), hand, c, 0),
              closure_key(box, load_hand('sdh'), c, 0),
              closure_key(box, hand, replace(c, pose=moved), 0),
              closure_key(box, hand, replace(c, preshape={**c.preshape, 'x': 0.1}), 0),
              closure_key(box, hand, replace(c, approach={**c.approach, 'standoff': 0.003}), 0),
              closure_key(box, hand, replace(c, approach={**c.approach,
                                                          'support_margin': 0.02}), 0),
              closure_key(box, hand, c, 0, config={'closure': {'settle_steps': 13}})]
    assert key not in others and len(set(others)) == len(others)


def test_a_repeated_evaluation_is_served_from_the_cache_bit_for_bit(setting):
    pipeline, candidates = setting
    box, hand = pipeline.object('box'), pipeline.hand('barrett')
    first = pipeline.evaluate('box', candidates, 0.4)
    hits = CLOSURES.hits
    again = pipeline.evaluate('box', candidates, 0.4)
    assert CLOSURES.hits - hits == len(candidates)
    assert all(r.info.get('cached') for r in again) and not any('cached' in r.info for r in first)
    fresh = [close_candidate(box, hand, c) for c in candidates]
    assert json.dumps([digest(r) for r in again]) == json.dumps([digest(r) for r in fresh])
    assert json.dumps([digest(r) for r in first]) == json.dumps([digest(r) for r in fresh])
    # a caller changing what it got does not change what is kept
    again[0].metrics, again[0].info['x'] = None, 1
    third = pipeline.evaluate('box', candidates[:1], 0.4)[0]
    assert third.metrics is not None or first[0].metrics is None
    assert 'x' not in third.info


def test_metrics_are_evaluated_once_at_the_hands_friction(setting, monkeypatch):
    pipeline, candidates = setting
    calls = []
    real = ranking.evaluate_contacts

    def counted(*args, **kwargs):
        calls.append(args)
        return real(*args, **kwargs)

    monkeypatch.setattr(ranking, 'evaluate_contacts', counted)
    fresh = GraspPipeline(tables=False)
    same = fresh.evaluate('box', candidates, friction=0.4)   # Barrett's own mu
    assert calls == []
    other = fresh.evaluate('box', candidates, friction=0.7)
    ok = [i for i, r in enumerate(other) if r.status == 'ok']
    assert ok and len(calls) == len(ok)
    # the wrench-space metrics follow mu
    assert any(not np.allclose(same[i].metrics.values, other[i].metrics.values, equal_nan=True)
               for i in ok if same[i].metrics is not None and other[i].metrics is not None)


def test_the_grasp_tables_and_the_evaluator_share_their_closures(setting, monkeypatch):
    pipeline, _ = setting
    box, hand = pipeline.object('box'), pipeline.hand('barrett')
    params = CandidateParams(max_candidates=10)
    table = grasp_tables.load_table(box, hand, params, 3)
    evaluated = pipeline.evaluate('box', table.candidates)

    def refuse(*args, **kwargs):
        raise AssertionError('closed again')

    monkeypatch.setattr(grasp_tables, 'close_many', refuse)
    found = grasp_tables.closures(table, box, hand, table.candidates, save=False)
    assert json.dumps([digest(r) for r in found]) == json.dumps([digest(r) for r in evaluated])
    assert not any('cached' in r.info for r in found)


def test_the_cache_is_bounded():
    cache = ClosureCache(maxsize=3)
    from graspq_core.closure import ClosureResult
    for i in range(5):
        cache.put(str(i), ClosureResult('no_contact', info={'client': 1}))
    assert len(cache) == 3 and cache.get('0') is None
    kept = cache.get('4')
    assert kept is not None and 'client' not in kept.info and kept.info['cached']
