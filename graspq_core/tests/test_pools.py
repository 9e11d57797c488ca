"""What a long-running node keeps: pybullet clients and bodies stay bounded over repeated requests.

The soak (docs/reliability.md, "Soak") found the candidate generator and the metric evaluator
growing by 200+ MiB: each of their executor threads built its own closure world (a pybullet
client of 20-30 MiB) for every object and hand it happened to meet. These tests count clients and
bodies, not memory, so they fail the same way on every machine.
"""

import threading

import pybullet as pb
import pytest

from graspq_core.caching import SharedPool
from graspq_core.closure import close as close_module
from graspq_core.closure import close_candidate, closure_world
from graspq_core.execution.handmade import top_down_candidate
from graspq_core.hands import load_hand
from graspq_core.objects import load_object
from graspq_core.ranking import GraspPipeline

#: pybullet's own limit on client ids (MAX_PHYSICS_CLIENTS in pybullet.c)
MAX_CLIENTS = 1024


def clients():
    """The pybullet clients connected in this process."""
    return {c for c in range(MAX_CLIENTS) if pb.isConnected(c)}


def bodies(client_ids):
    return sum(pb.getNumBodies(physicsClientId=c) for c in client_ids)


def in_turn(n_threads, func, rounds=1):
    """Run ``func(i)`` in ``n_threads`` threads, one after the other (as an executor serving
    serial requests on whichever thread is free), ``rounds`` times; returns the results."""
    out = []
    for _ in range(rounds):
        for i in range(n_threads):
            t = threading.Thread(target=lambda i=i: out.append(func(i)))
            t.start()
            t.join()
    return out


# --- SharedPool ----------------------------------------------------------------------------------
def test_a_pool_lends_one_value_to_threads_taking_turns():
    pool = SharedPool(4)

    def use(_):
        with pool.borrow('k', object) as value:
            return value
    values = in_turn(4, use, rounds=3)
    assert pool.made == 1 and len({id(v) for v in values}) == 1
    assert pool.idle() == 1 and pool.lent() == 0


def test_a_pool_makes_as_many_values_as_are_in_use_at_once():
    pool = SharedPool(4)
    barrier = threading.Barrier(3)
    seen = []

    def use():
        with pool.borrow('k', object) as value:
            seen.append(value)
            barrier.wait(timeout=10)   # all three hold one at once
    threads = [threading.Thread(target=use) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert pool.made == 3 and len({id(v) for v in seen}) == 3 and pool.idle() == 3
    for _ in range(3):
        with pool.borrow('k', object):
            pass
    assert pool.made == 3   # idle ones are reused


def test_a_pool_keeps_at_most_max_idle_values_and_evicts_the_oldest():
    closed = []
    pool = SharedPool(2, on_evict=closed.append)
    for key in 'abcd':
        with pool.borrow(key, lambda key=key: key):
            pass
    assert pool.idle() == 2 and pool.values() == ['c', 'd'] and closed == ['a', 'b']
    with pool.borrow('c', lambda: 'c2') as value:
        assert value == 'c'   # the idle one, not a new one
    pool.clear()
    assert pool.idle() == 0 and sorted(closed) == ['a', 'b', 'c', 'd']


def test_a_pool_drops_a_dead_value_instead_of_lending_it():
    pool = SharedPool(2, alive=lambda v: v['alive'])
    with pool.borrow('k', lambda: {'alive': True}) as value:
        pass
    value['alive'] = False
    with pool.borrow('k', lambda: {'alive': True}) as again:
        assert again is not value
    assert pool.made == 2 and pool.idle() == 1


def test_a_pool_refuses_a_zero_bound():
    with pytest.raises(ValueError):
        SharedPool(0)


# --- closure worlds ------------------------------------------------------------------------------
@pytest.fixture
def fresh_worlds(monkeypatch):
    """An empty pool of closure worlds for the test (its worlds closed afterwards)."""
    pool = close_module._new_pool()
    monkeypatch.setattr(close_module, 'WORLDS', pool)
    yield pool
    pool.clear()


@pytest.fixture(scope='module')
def box_and_candidate():
    obj, hand = load_object('box'), load_hand('barrett')
    with closure_world(obj, hand) as world:
        candidate = top_down_candidate(world, 0, standoff=0.01, candidate_id='td')
    candidate.approach = {'standoff': 0.01}
    return obj, hand, candidate


def test_closing_from_many_threads_in_turn_uses_one_world(fresh_worlds, box_and_candidate):
    obj, hand, candidate = box_and_candidate
    before = clients()
    results = in_turn(4, lambda _: close_candidate(obj, hand, candidate, 0), rounds=3)
    new = clients() - before
    # one pybullet client for 12 closings on 4 threads (per-thread worlds made 4), and its
    # bodies (plane, table, hand, object) do not grow with the closings
    assert fresh_worlds.made == 1 and len(new) == 1
    assert bodies(new) == 4
    assert len({(r.status, r.steps) for r in results}) == 1
    assert all(r.grasp.joint_positions.tolist() == results[0].grasp.joint_positions.tolist()
               for r in results)


def test_concurrent_closings_get_worlds_of_their_own_and_the_idle_ones_are_bounded(
        fresh_worlds, box_and_candidate, monkeypatch):
    obj, hand, candidate = box_and_candidate
    barrier = threading.Barrier(3)
    held = []

    def hold(_):
        with closure_world(obj, hand) as world:
            held.append(world)
            barrier.wait(timeout=60)
    threads = [threading.Thread(target=hold, args=(i,)) for i in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len({id(w) for w in held}) == 3 and fresh_worlds.made == 3
    # a pool bounded to 2 idle worlds closes the third when it comes back
    small = close_module.SharedPool(2, on_evict=close_module._close_world,
                                    alive=close_module._connected)
    monkeypatch.setattr(close_module, 'WORLDS', small)
    barrier.reset()
    held.clear()
    before = clients()
    threads = [threading.Thread(target=hold, args=(i,)) for i in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert small.made == 3 and small.idle() == 2
    assert len(clients() - before) == 2
    small.clear()


def test_repeated_evaluations_keep_the_clients_and_bodies_of_the_first(fresh_worlds,
                                                                       box_and_candidate):
    # the metric evaluator's path: GraspPipeline.evaluate with a friction, request after request
    # on whichever executor thread is free
    _, _, candidate = box_and_candidate
    pipeline = GraspPipeline(tables=False)
    pipeline.evaluate('box', [candidate], friction=0.4)
    before = clients()
    counted = bodies(before)
    in_turn(4, lambda _: pipeline.evaluate('box', [candidate] * 2, friction=0.4), rounds=2)
    assert clients() == before and bodies(before) == counted
    assert fresh_worlds.made == 1


def test_the_support_filter_borrows_the_closure_world(fresh_worlds, box_and_candidate):
    # the candidate generator's path: generate_counted with an object pose
    from graspq_core.types import Pose
    obj, hand, _ = box_and_candidate
    pipeline = GraspPipeline()
    with closure_world(obj, hand) as world:
        pose = Pose.from_matrix(world.resting_pose(0), 'world')
    before = clients()
    answers = in_turn(4, lambda _: pipeline.generate_counted('box', 'barrett', 12, 1, pose),
                      rounds=2)
    assert clients() == before and fresh_worlds.made == 1 and fresh_worlds.lent() == 0
    assert len({tuple(c.id for c in cands) for cands, _ in answers}) == 1


def test_reachability_checkers_are_shared_by_threads_taking_turns(box_and_candidate):
    obj, hand, candidate = box_and_candidate
    pipeline = GraspPipeline(tables=False)
    with pipeline.reachability('box', 'barrett') as checker:
        pose = checker.world.resting_pose(0)
    before = clients()

    def check(_):
        with pipeline.reachability('box', 'barrett') as checker:
            return checker.check(candidate, pose).reason
    reasons = in_turn(4, check, rounds=2)
    # a checker is two clients (world and kinematics); per-thread checkers made four of them
    assert clients() == before and pipeline._checkers.made == 1
    assert len(set(reasons)) == 1
    pipeline._checkers.clear()
