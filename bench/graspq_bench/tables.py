"""``graspq bench tables``: RankGrasps in process, cold (no grasp table) vs warm (table stored).

For each candidate count (``--candidates 200,1000``) and a fresh cache directory: a cold call
(``GraspPipeline.rank_detailed`` on the executor's resting pose: candidates generated, the
support-filtered ones closed on all cores, the table written, reachability, prediction), then
warm calls of the same pipeline (a running ranker; the target), and of new pipelines (which build
their arm model for the reachability checks again) whose table comes from memory or from disk.
The pool start-up of the first cold call is included (that is what a
first request pays); ``cold_pool_up`` is a cold call of another seed with the workers already up.
Target: warm <= 10 % of cold. The ROS-service side is ``graspq bench rank``.
"""

import json
import os
import statistics
import sys
import tempfile
import time


#: What the figures include and leave out (printed by ``graspq bench``, kept in
#: results.md).
SCOPE = {
    'includes': ('GraspPipeline.rank_detailed in process: cold (fresh cache, pool start-up '
                 'included) and warm calls of the same and of new pipelines'),
    'leaves_out': ('the ROS services (graspq bench rank)')}

TARGET = 0.10


def add_arguments(p):
    p.add_argument('--object', default='bottle')
    p.add_argument('--hand', default='barrett')
    p.add_argument('--candidates', default='200,1000', help='comma-separated candidate counts')
    p.add_argument('--repeat', type=int, default=3, help='warm calls, median kept')


def _timed(func):
    start = time.perf_counter()
    out = func()
    return time.perf_counter() - start, out


def measure(object_id, hand, n, repeat, predictor, pose, seed):
    from graspq_core import grasp_tables
    from graspq_core.ranking import GraspPipeline
    pipeline = GraspPipeline()

    def call(p, s=seed):
        return p.rank_detailed(object_id, hand, predictor, 10, max_candidates=n, seed=s,
                               object_pose=pose)
    cold_s, cold = _timed(lambda: call(pipeline))
    memory = [_timed(lambda: call(GraspPipeline()))[0] for _ in range(repeat)]
    disk = []
    for _ in range(repeat):
        grasp_tables.forget_tables()
        disk.append(_timed(lambda: call(GraspPipeline()))[0])
    same = []
    for _ in range(repeat):       # the same pipeline, as in a running ranker
        t, warm = _timed(lambda: call(pipeline))
        same.append(t)
    cold_up_s, _ = _timed(lambda: call(pipeline, seed + 1))
    warm_s = statistics.median(same)
    same = [g.candidate.id for g in warm.ranked] == [g.candidate.id for g in cold.ranked]
    return {'candidates': n, 'after_support': cold.n_candidates, 'ranked': len(cold.ranked),
            'cold_s': cold_s, 'cold_pool_up_s': cold_up_s, 'warm_same_pipeline_s': warm_s,
            'warm_same_ratio': warm_s / cold_s,
            'warm_memory_s': statistics.median(memory), 'warm_disk_s': statistics.median(disk),
            'warm_ratio': statistics.median(memory) / cold_s,
            'warm_disk_ratio': statistics.median(disk) / cold_s,
            'warm_ratio_pool_up': statistics.median(memory) / cold_up_s,
            'same_ranking': same, 'dropped_cold': cold.dropped}


def run(args):
    from graspq_core import grasp_tables
    from graspq_core.learning import load_default_predictor
    from graspq_core.ranking import GraspPipeline
    from graspq_core.types import Pose
    counts = [int(c) for c in args.candidates.split(',') if c.strip()]
    previous = os.environ.get('GRASPQ_CACHE')
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        os.environ['GRASPQ_CACHE'] = tmp
        try:
            predictor = load_default_predictor()
            with GraspPipeline().reachability(args.object, args.hand) as checker:
                pose = Pose.from_matrix(checker.world.resting_pose(0), 'world')
            for k, n in enumerate(counts):
                rows.append(measure(args.object, args.hand, n, args.repeat, predictor, pose,
                                    seed=10 * k))
                print(f'bench tables: {n} candidates done', file=sys.stderr)
        finally:
            grasp_tables.shutdown()
            grasp_tables.forget_tables()
            if previous is None:
                os.environ.pop('GRASPQ_CACHE', None)
            else:
                os.environ['GRASPQ_CACHE'] = previous
    ok = all(r['warm_same_ratio'] <= TARGET and r['same_ranking'] for r in rows)
    out = {'bench': 'tables', 'object': args.object, 'hand': args.hand, 'cores': os.cpu_count(),
           'load_average_1min': os.getloadavg()[0], 'target': TARGET, 'targets_met': ok,
           'rows': rows}
    if args.json:
        print(json.dumps(out))
        return 0 if ok else 1
    print(f'graspq bench tables: RankGrasps in process, {args.object} x {args.hand}, '
          f'{os.cpu_count()} cores, 1-min load {out["load_average_1min"]:.1f}')
    for r in rows:
        print(f'{r["candidates"]:>5} candidates ({r["after_support"]} above the table): cold '
              f'{r["cold_s"]:.2f} s (pool up: {r["cold_pool_up_s"]:.2f} s), warm '
              f'{r["warm_same_pipeline_s"]:.3f} s in the same pipeline '
              f'({100 * r["warm_same_ratio"]:.1f} % of cold); a new pipeline (its arm model built '
              f'again): {r["warm_memory_s"]:.3f} s table in memory / {r["warm_disk_s"]:.3f} s '
              f'from disk ({100 * r["warm_ratio"]:.1f} % / {100 * r["warm_disk_ratio"]:.1f} %); '
              f'same ranking: {r["same_ranking"]}')
    print(f'target warm <= {100 * TARGET:.0f} % of cold: {"ok" if ok else "NOT met"}')
    return 0 if ok else 1
