"""``graspq bench closure``: closed candidates per second on one core, Barrett and SDH on the bottle.

Target: at least 50 candidates per second per core. One process, one pybullet client;
candidates come from the approach-ray generator (Table 4.2 defaults, seed 0) and are closed in
turn until the time budget runs out (the first closing, which loads the meshes, is not timed).
"""

import json
import time

TARGET = 50.0


def measure(hand_name, object_id='bottle', seconds=10.0, max_candidates=1000):
    """Candidates closed per second for one hand and object.

    Returns
    -------
    dict: hand, object, candidates, seconds, per_second, statuses (counts), mean_steps
    """
    from graspq_core.candidates import CandidateParams, generate_candidates
    from graspq_core.closure import close_candidate
    from graspq_core.hands import load_hand
    from graspq_core.objects import load_object
    obj = load_object(object_id)
    hand = load_hand(hand_name)
    cands = generate_candidates(obj, hand, CandidateParams(max_candidates=max_candidates), seed=0)
    close_candidate(obj, hand, cands[0])
    statuses, steps, n = {}, 0, 0
    start = time.perf_counter()
    while time.perf_counter() - start < seconds and n < len(cands):
        r = close_candidate(obj, hand, cands[n])
        statuses[r.status] = statuses.get(r.status, 0) + 1
        steps += r.steps
        n += 1
    elapsed = time.perf_counter() - start
    return {'hand': hand.name, 'object': obj.id, 'candidates': n, 'seconds': round(elapsed, 3),
            'per_second': round(n / elapsed, 2), 'statuses': statuses,
            'mean_steps': round(steps / max(n, 1), 1), 'target': TARGET}


def run(args):
    seconds = args.seconds or 10.0
    rows = [measure(name, seconds=seconds) for name in ('barrett', 'sdh')]
    if args.json:
        print(json.dumps({'bench': 'closure', 'results': rows}))
    else:
        for r in rows:
            mark = 'ok' if r['per_second'] >= TARGET else 'BELOW TARGET'
            print(f'closure {r["hand"]:<8} on {r["object"]}: {r["per_second"]:7.1f} candidates/s/core '
                  f'({r["candidates"]} in {r["seconds"]:.1f} s, mean {r["mean_steps"]} steps, '
                  f'{r["statuses"]}) target {TARGET:.0f}: {mark}')
    return 0
