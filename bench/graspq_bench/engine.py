"""``graspq bench engine``: campaign throughput on the local pool and on Ray, in one run.

The campaign's hot loop as ``run_campaign`` runs it: clusters of tries (stopping rule 3-5, pose
and joint streams recorded) of the Barrett hand on the light box, run by an engine's workers and
written by this process into ``tries.csv`` and a bag
(:class:`graspq_core.execution.try_log.TryLog`).
Every engine runs the same clusters (top-down candidates of different standoffs, rolls and
offsets, seed 0) after one warm-up cluster per worker (imports, object, hand and IK loaded), so
the figures are the steady state; the start-up is reported beside them.

Configurations: local with 1 job (in this process), local with 2 workers, Ray with 1 and 2 actors
on a Ray instance of this machine started by the bench. Figures: tries per hour (tries / wall
time of the measured batch, the driver's writing included), Ray's scaling efficiency at 2
workers (tries/h with 2 / (2 x tries/h with 1); target >= 0.9), the overhead per task (the gap
between two tasks on one worker, :mod:`graspq_core.engine.stats`; target <= 5 % of the work per
task), the driver's writing time per try (with and without streams: the ceiling of one driver),
and whether every configuration wrote the same tries.
"""

import json
import math
import os
import shutil
import tempfile
import time
from pathlib import Path


#: What the figures include and leave out (printed by ``graspq bench``, kept in
#: results.md).
SCOPE = {
    'includes': ('campaign clusters on the local pool and on Ray after one warm-up cluster '
                 "per worker; the driver's writing included; start-up reported apart"),
    'leaves_out': ("the engines' start-up (reported apart)")}

#: (label, engine, workers)
CONFIGS = (('local-1', 'local', 1), ('local-2', 'local', 2), ('ray-1', 'ray', 1),
           ('ray-2', 'ray', 2))
SECONDS_PER_CLUSTER = 4.5     # all four configurations together, on this machine


def add_arguments(parser):
    parser.add_argument('--clusters', type=int, default=None,
                        help='clusters per configuration (default: from --seconds, else 24)')
    parser.add_argument('--configs', default=','.join(c[0] for c in CONFIGS),
                        help='which configurations (default all: local-1,local-2,ray-1,ray-2)')


def _tasks(count, variant='light'):
    """``count`` cluster tasks (distinct candidates) and the settings of their workers."""
    import dataclasses

    from graspq_core.execution.clusters import StopRule
    from graspq_core.execution.handmade import top_down_candidate, upright_orientation
    from graspq_core.simulation.world import World
    from graspq_core.objects import load_object
    obj = load_object('box', variant=variant)
    world = World.create(obj, 'barrett')
    orientation = upright_orientation(obj)
    tasks = []
    for i in range(count):
        cand = top_down_candidate(world, orientation, standoff=(0.01, 0.02, 0.03)[i % 3],
                                  roll=0.35 * ((i // 3) % 5),
                                  offset=(0.004 * ((i // 15) % 3 - 1), 0.0),
                                  candidate_id=f'bench-{i:03d}')
        tasks.append({'candidate': dataclasses.replace(cand), 'orientation_id': orientation,
                      'variant': variant, 'rule': StopRule.parse('3-5'), 'seed': 0})
    world.close()
    settings = {'object_spec': {'name': 'box'}, 'hand': 'barrett', 'config': None,
                'config_path': None, 'record_stream': True}
    return tasks, settings


def _warmup_task(task, i):
    import dataclasses
    cand = dataclasses.replace(task['candidate'], id=f'warmup-{i}')
    return dict(task, candidate=cand)


def measure(engine_name, workers, tasks, settings, out_dir):
    """Run ``tasks`` on one engine configuration; returns its figures."""
    from graspq_core.engine import make_engine
    from graspq_core.execution import worker
    from graspq_core.execution.try_log import TryLog
    out_dir = Path(out_dir)
    weight = lambda out: len(out['results'])      # noqa: E731
    t0 = time.perf_counter()
    with make_engine(engine_name, workers, initializer=worker.init,
                     initargs=(settings,)) as engine:
        if engine.name == 'ray':
            engine.start(workers, wait=True)       # every actor up before the warm-up
        warm = [_warmup_task(tasks[0], i) for i in range(workers)]
        for _ in engine.as_completed(worker.run_cluster_task, warm, weight=weight):
            pass
        startup = time.perf_counter() - t0
        log = TryLog(out_dir / 'tries.csv', str(out_dir / 'bag'))
        start, writing, clusters = time.perf_counter(), 0.0, []
        with log:
            for _, out in engine.as_completed(worker.run_cluster_task, tasks, weight=weight):
                t = time.perf_counter()
                log.write_cluster(out['results'])
                writing += time.perf_counter() - t
                clusters.append(out['results'])
        wall = time.perf_counter() - start
        summary = engine.summary('tries', batch=engine.log.batches)
    # the driver's own cost per try: writing with streams (as measured) and without
    bare = TryLog(out_dir / 'bare' / 'tries.csv', str(out_dir / 'bare' / 'bag'))
    t = time.perf_counter()
    with bare:
        for results in clusters:
            bare.write_cluster([_without_stream(r) for r in results])
    bare_s = time.perf_counter() - t
    return {'engine': engine_name, 'workers': workers, 'clusters': len(tasks),
            'tries': log.tries, 'scores': dict(log.counts), 'wall_s': wall,
            'tries_per_hour': 3600.0 * log.tries / wall,
            'startup_s': startup, 'work_per_task_s': summary['work_per_task_s'],
            'driver_write_per_try_s': writing / max(1, log.tries),
            'driver_write_per_try_no_stream_s': bare_s / max(1, log.tries),
            'overhead_per_task_s': summary['overhead_per_task_s'],
            'overhead_share': summary['overhead_share'], 'idle_share': summary['idle_share'],
            'cpu_share': summary['cpu_share'],
            'tries_per_worker_cpu_hour': 3600.0 * log.tries / summary['cpu_s']
            if summary['cpu_s'] > 0 else 0.0,
            'per_worker': [{k: w[k] for k in ('worker', 'tasks', 'tries', 'tries_per_hour',
                                              'busy_share', 'cpu_share')}
                           for w in summary['per_worker']]}


def _without_stream(result):
    import copy
    out = copy.copy(result)
    out.stream = None
    return out


def _rows(path):
    from graspq_core.datasets_io import read_tries_csv
    rows = sorted(read_tries_csv(str(path)), key=lambda r: r['try_id'])
    return [{k: ('nan' if isinstance(v, float) and math.isnan(v) else v) for k, v in r.items()}
            for r in rows]


def run(args):
    count = args.clusters or (max(4, int(args.seconds / SECONDS_PER_CLUSTER)) if args.seconds
                              else 24)
    wanted = [c for c in CONFIGS if c[0] in args.configs.split(',')]
    tasks, settings = _tasks(count)
    load = os.getloadavg()[0]
    tmp = Path(tempfile.mkdtemp(prefix='graspq-bench-engine-'))
    results, rows = {}, {}
    try:
        for label, engine_name, workers in wanted:
            results[label] = measure(engine_name, workers, tasks, settings, tmp / label)
            rows[label] = _rows(tmp / label / 'tries.csv')
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
        import sys
        if 'ray' in sys.modules and sys.modules['ray'].is_initialized():
            sys.modules['ray'].shutdown()
    figures = {'object': 'box', 'hand': 'barrett', 'rule': '3-5', 'record_stream': True,
               'clusters': count, 'cores': os.cpu_count(), 'load_average_1min_before': load,
               'load_average_1min_after': os.getloadavg()[0], 'configs': results}
    tph = {k: v['tries_per_hour'] for k, v in results.items()}
    cpu = {k: v['tries_per_worker_cpu_hour'] for k, v in results.items()}
    for kind in ('local', 'ray'):
        one, two = tph.get(f'{kind}-1'), tph.get(f'{kind}-2')
        if one and two:
            figures[f'{kind}_scaling_efficiency_2'] = two / (2 * one)
            # per CPU second the workers got: what is left when other processes take cores
            figures[f'{kind}_scaling_efficiency_2_per_cpu'] = cpu[f'{kind}-2'] / cpu[f'{kind}-1']
    if 'ray-1' in tph and 'local-1' in tph:
        figures['ray_1_vs_local_1'] = tph['ray-1'] / tph['local-1']
    if 'ray-2' in tph and 'local-2' in tph:
        figures['ray_2_vs_local_2'] = tph['ray-2'] / tph['local-2']
    ray_overhead = [results[k]['overhead_share'] for k in ('ray-1', 'ray-2') if k in results]
    if ray_overhead:
        figures['ray_overhead_share_max'] = max(ray_overhead)
    writes = [r['driver_write_per_try_s'] for r in results.values()]
    bare = [r['driver_write_per_try_no_stream_s'] for r in results.values()]
    if writes:
        figures['driver_write_per_try_s'] = min(writes)
        figures['driver_write_per_try_no_stream_s'] = min(bare)
    reference = next(iter(rows.values()), None)
    figures['same_tries'] = all(r == reference for r in rows.values())
    figures['targets'] = {'ray_scaling_efficiency_2 >= 0.9':
                          figures.get('ray_scaling_efficiency_2', 0) >= 0.9,
                          'ray overhead per task <= 5 % of its work':
                          figures.get('ray_overhead_share_max', 1) <= 0.05}
    if args.json:
        print(json.dumps(figures, default=float))
        return 0
    print(f'engine bench: {count} clusters (box x barrett, tries 3-5, streams on) per '
          f'configuration; {os.cpu_count()} cores, load {load:.2f} before, '
          f'{os.getloadavg()[0]:.2f} after')
    for label, r in results.items():
        workers = ', '.join(f'{w["worker"]} {w["tries_per_hour"]:.0f}/h' for w in r['per_worker'])
        print(f'  {label:<8} {r["tries"]:>4} tries in {r["wall_s"]:6.1f} s -> '
              f'{r["tries_per_hour"]:7.0f} tries/h ({workers}); overhead '
              f'{1e3 * r["overhead_per_task_s"]:.1f} ms per task = '
              f'{100 * r["overhead_share"]:.2f} % of {r["work_per_task_s"]:.2f} s; '
              f'start-up {r["startup_s"]:.1f} s; workers on a CPU {100 * r["cpu_share"]:.0f} % '
              f'of their task time, {r["tries_per_worker_cpu_hour"]:.0f} tries per worker '
              f'CPU-hour')
    for key in ('ray_scaling_efficiency_2', 'ray_scaling_efficiency_2_per_cpu',
                'local_scaling_efficiency_2', 'local_scaling_efficiency_2_per_cpu',
                'ray_1_vs_local_1', 'ray_2_vs_local_2'):
        if key in figures:
            print(f'  {key}: {figures[key]:.3f}')
    if 'driver_write_per_try_s' in figures:
        print(f'  driver writing per try: {1e3 * figures["driver_write_per_try_s"]:.1f} ms with '
              f'streams, {1e3 * figures["driver_write_per_try_no_stream_s"]:.1f} ms without')
    print(f'  same tries in every configuration: {figures["same_tries"]}; targets: '
          + ', '.join(f'{k}: {"met" if v else "NOT met"}' for k, v in figures['targets'].items()))
    return 0
