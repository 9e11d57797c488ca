"""Concurrency that is correct, not just non-crashing: every stage answers a request among ten
concurrent callers exactly as it answers it alone.

The answers are compared whole (every field but the header stamps; NaN equal to NaN) with the
sequential answers recorded first. The RankGrasps figures (10 clients x 20 calls, p50 / p99
latency) are printed and written to log/reliability/concurrency.json.
"""

import json
import os
import random
import threading
import time

import pytest

from conftest import call, Client, resting_pose, ROOT, world_pose
from test_corpus import canon

pytestmark = pytest.mark.ros
CLIENTS = 10
CALLS = 20


def _rank_requests():
    from graspq_msgs.srv import RankGrasps
    out = []
    for i in range(CALLS):
        out.append(RankGrasps.Request(
            # upright objects: with the object resting on the table most box and mug candidates
            # reach below it or close on nothing
            object_id='cylinder' if i % 4 == 2 else 'bottle', hand=('barrett', 'sdh')[(i // 2) % 2],
            max_grasps=4, max_candidates=16, seed=100 + i,
            object_pose=resting_pose('cylinder' if i % 4 == 2 else 'bottle',
                                     0.55 + 0.01 * (i % 5), -0.05 + 0.02 * (i % 3))))
    return out


def _concurrently(srv_type, name, requests, calls_per_client):
    """CLIENTS nodes, each calling ``calls_per_client`` requests (shuffled) at once.

    Returns a list of (request index, response, latency s).
    """
    helper = Client('concurrency_clients')
    nodes = [helper.node] + [__import__('rclpy').create_node(f'client_{k}',
                                                             context=helper.context)
                             for k in range(1, CLIENTS)]
    for n in nodes[1:]:
        helper.executor.add_node(n)
    clients = [n.create_client(srv_type, name) for n in nodes]
    for c in clients:
        assert c.wait_for_service(timeout_sec=30)
    results, lock = [], threading.Lock()
    start = threading.Barrier(CLIENTS)

    def worker(k):
        order = [(j + k) % len(requests) for j in range(calls_per_client)]
        random.Random(k).shuffle(order)
        start.wait()
        for j in order:
            t0 = time.perf_counter()
            future = clients[k].call_async(requests[j])
            done = threading.Event()
            future.add_done_callback(lambda _, done=done: done.set())
            assert done.wait(600), f'{name} did not answer'
            with lock:
                results.append((j, future.result(), time.perf_counter() - t0))

    threads = [threading.Thread(target=worker, args=(k,)) for k in range(CLIENTS)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(900)
    helper.close()
    assert len(results) == CLIENTS * calls_per_client
    return results


def _percentile(values, q):
    values = sorted(values)
    return values[min(len(values) - 1, int(round(q / 100 * (len(values) - 1))))]


def test_ten_concurrent_rank_clients_get_the_sequential_answers(suite):
    from graspq_msgs.srv import RankGrasps
    requests = _rank_requests()
    sequential, seq_latency = [], []
    for req in requests:
        t0 = time.perf_counter()
        answer = call(suite['node'], RankGrasps, '/graspq/rank_grasps', req)
        seq_latency.append(time.perf_counter() - t0)
        assert answer.success, answer.message
        sequential.append(canon(answer))
    # different answers to tell apart, most of them with ranked grasps
    assert len(set(sequential)) >= CALLS * 3 // 4
    assert sum(1 for a in sequential if dict(a)['grasps']) >= CALLS * 3 // 4
    t0 = time.perf_counter()
    results = _concurrently(RankGrasps, '/graspq/rank_grasps', requests, CALLS)
    wall = time.perf_counter() - t0
    wrong = [j for j, answer, _ in results if canon(answer) != sequential[j]]
    assert not wrong, f'{len(wrong)} of {len(results)} concurrent answers differ: {wrong[:5]}'
    latency = [dt for _, _, dt in results]
    figures = {'clients': CLIENTS, 'calls_per_client': CALLS, 'answers': len(results),
               'equal_to_sequential': len(results) - len(wrong),
               'p50_s': round(_percentile(latency, 50), 3),
               'p99_s': round(_percentile(latency, 99), 3),
               'sequential_p50_s': round(_percentile(seq_latency, 50), 3),
               'wall_s': round(wall, 1),
               'throughput_per_s': round(len(results) / wall, 2)}
    os.makedirs(os.path.join(ROOT, 'log', 'reliability'), exist_ok=True)
    with open(os.path.join(ROOT, 'log', 'reliability', 'concurrency.json'), 'w') as f:
        json.dump(figures, f, indent=2)
    print('\nconcurrent RankGrasps:', json.dumps(figures))


def test_each_stage_answers_concurrent_callers_as_it_answers_one(suite):
    from graspq_msgs.srv import EvaluateGrasps, GenerateCandidates, PredictGrasps
    node = suite['node']
    # the probe's case: the same generation with an object pose, alone and among ten callers
    gen = [GenerateCandidates.Request(object_id=o, hand='barrett', max_candidates=200, seed=s,
                                      quiet=True, object_pose=world_pose())
           for o, s in (('bottle', 0), ('box', 1), ('mug', 2))]
    gen_ref = [canon(call(node, GenerateCandidates, '/graspq/generate_candidates', r))
               for r in gen]
    results = _concurrently(GenerateCandidates, '/graspq/generate_candidates', gen, 3)
    assert all(canon(a) == gen_ref[j] for j, a, _ in results)
    # and it gives the same answer again afterwards (nothing was corrupted for good)
    assert canon(call(node, GenerateCandidates, '/graspq/generate_candidates',
                      gen[0])) == gen_ref[0]

    candidates = call(node, GenerateCandidates, '/graspq/generate_candidates',
                      GenerateCandidates.Request(object_id='bottle', hand='sdh', max_candidates=24,
                                                 seed=7, quiet=True)).candidates.candidates
    ev = [EvaluateGrasps.Request(object_id='bottle', candidates=candidates[k::3])
          for k in range(3)]
    ev_answers = [call(node, EvaluateGrasps, '/graspq/evaluate_grasps', r) for r in ev]
    ev_ref = [canon(a) for a in ev_answers]
    results = _concurrently(EvaluateGrasps, '/graspq/evaluate_grasps', ev, 1)
    assert all(canon(a) == ev_ref[j] for j, a, _ in results)

    closed = [e for a in ev_answers for e in a.evaluations if e.closure_status == 0]
    assert len(closed) >= 3
    pr = [PredictGrasps.Request(evaluations=closed[k:]) for k in range(3)]
    pr_ref = [canon(call(node, PredictGrasps, '/graspq/predict_grasps', r)) for r in pr]
    results = _concurrently(PredictGrasps, '/graspq/predict_grasps', pr, 3)
    assert all(canon(a) == pr_ref[j] for j, a, _ in results)
