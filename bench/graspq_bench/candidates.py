"""``graspq bench candidates``: approach-ray and random candidates per second on a few objects."""

import json
import sys
import time
from types import SimpleNamespace

from graspq_core.candidates import METHODS, CandidateParams, generate_candidates
from graspq_core.objects import load_object


#: What the figures include and leave out (printed by ``graspq bench``, kept in
#: results.md).
SCOPE = {
    'includes': ('generate_candidates, thesis sampler (rays and random) on four built-ins '
                 'with a stand-in hand (name, palm offset, four empty preshapes)'),
    'leaves_out': ('the table sampler, the support filter, loading the object and a real hand')}


def run(args):
    """Candidates per second for both methods on four built-in objects."""
    # A stand-in with four preshapes like the Barrett's, so the bench does not need a hand model.
    hand = SimpleNamespace(name='bench', palm_offset=0.05, preshapes=[{}] * 4)
    budget = args.seconds or 1.0
    rows = []
    for object_id in ('bottle', 'toaster', 'duck', 'bowl'):
        obj = load_object(object_id)
        for method in METHODS:
            params = CandidateParams(sampler='thesis', method=method)
            count, runs, start = 0, 0, time.perf_counter()
            while time.perf_counter() - start < budget or runs == 0:
                count += len(generate_candidates(obj, hand, params, seed=runs))
                runs += 1
            elapsed = time.perf_counter() - start
            rows.append({'object': object_id, 'method': method, 'runs': runs,
                         'candidates_per_s': count / elapsed, 'ms_per_1000': 1e3 * elapsed / runs})
    if args.json:
        print(json.dumps(rows))
    else:
        for row in rows:
            print(f'{row["object"]:<8} {row["method"]:<7} {row["candidates_per_s"]:>10.0f} cand/s '
                  f'{row["ms_per_1000"]:>8.1f} ms per 1000 candidates', file=sys.stdout)
    return 0
