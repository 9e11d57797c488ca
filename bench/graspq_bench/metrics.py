"""``graspq bench metrics``: full ten-metric evaluation against one bare ConvexHull per grasp.

For random 3-, 4- and 6-contact grasps (contacts on ellipsoids, one three-joint finger per contact
plus a palm joint), prints grasps per second of ``evaluate_batch`` on one core and on all cores,
and the ratio of the one-core evaluation time to the time of ``scipy.spatial.ConvexHull`` alone on
the same primitive wrenches, with scipy's default options and with the options graspq uses.
Targets: ratio <= 1.3, all cores >= 1.8 x one core (2 cores).
"""

import json
import os
import sys
import time

import numpy as np
from scipy.spatial import ConvexHull

from graspq_core.metrics import parallel
from graspq_core.metrics.evaluate import PARALLEL_MIN, evaluate_batch
from graspq_core.metrics.wrench_space import FAST_OPTIONS, primitive_wrenches
from graspq_core.types import Joint


#: What the figures include and leave out (printed by ``graspq bench``, kept in
#: results.md).
SCOPE = {
    'includes': ('evaluate_batch on random synthetic grasps (contacts on ellipsoids), one '
                 'core and a pool of all cores, against a bare ConvexHull of the same '
                 'wrenches'),
    'leaves_out': ("closing, reading contacts and the pool's start-up (workers started before"
                   ' timing)')}

CONTACT_COUNTS = (3, 4, 6)
RATIO_TARGET = 1.3
SPEEDUP_TARGET = 1.8


def random_grasp(n_contacts, rng):
    """One random grasp as a dict of :func:`evaluate_grasp` keyword arguments.

    Contacts lie on an ellipsoid (semi-axes 3-10 cm) with inward normals tilted by up to ~10 deg;
    contact i sits at the tip of finger i, whose three revolute joints lie on the segment from a
    palm point to the contact; one prismatic palm joint moves every contact.
    """
    axes = rng.uniform(0.03, 0.10, 3)
    center = rng.uniform(-0.5, 0.5, 3)
    direction = rng.normal(size=(n_contacts, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    surface = direction * axes
    normals = -surface / axes ** 2
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    normals += rng.normal(scale=0.1, size=normals.shape)
    palm = center + np.array([0.0, 0.0, -2.0]) * axes.max()
    joints = [Joint('palm', 'prismatic', palm, np.array([0.0, 0.0, 1.0]), 0.01, 0.0, 0.05)]
    contact_joints = []
    for i in range(n_contacts):
        tip = center + surface[i]
        chain = []
        for frac in (0.25, 0.5, 0.75):
            axis = np.cross(tip - palm, rng.normal(size=3))
            joints.append(Joint(f'f{i}_{frac}', 'revolute', palm + frac * (tip - palm), axis,
                                rng.uniform(0.0, 1.5), 0.0, 1.57))
            chain.append(len(joints) - 1)
        contact_joints.append((0, *chain))
    return dict(points=center + surface, normals=normals, center=center,
                distance_max=float(np.linalg.norm(axes)), joints=joints,
                contact_joints=contact_joints, area_max=float(np.pi * axes.max() ** 2),
                volume_max=10.0, friction=0.4, cone_edges=8)


def _spin(count):
    total = 0
    for i in range(count):
        total += i * i
    return total


def machine_ceiling(jobs, seconds=0.3):
    """Speedup of a pure-Python loop split over the same pool: what the machine allows right now.

    Other processes on the machine take cores away from the pool; this calibration runs at the
    same time as the measurement, so a low metrics speedup can be told apart from a busy machine.
    """
    count = 200_000
    start = time.perf_counter()
    _spin(count)
    count = int(count * seconds / max(time.perf_counter() - start, 1e-6))
    engine = parallel._engine(jobs)
    list(engine.map(_spin, [1000] * jobs))                     # wake the workers
    start = time.perf_counter()
    for _ in range(jobs):
        _spin(count)
    serial = time.perf_counter() - start
    start = time.perf_counter()
    list(engine.map(_spin, [count] * jobs))
    return serial / (time.perf_counter() - start)


def _pool_cpu_seconds(jobs):
    """CPU seconds used so far by the pool's workers (Linux /proc; NaN elsewhere)."""
    engine = parallel._engine(jobs)
    ticks = os.sysconf('SC_CLK_TCK') if hasattr(os, 'sysconf') else 100
    total = 0.0
    try:
        for pid in engine.worker_pids():
            with open(f'/proc/{pid}/stat') as stat:
                fields = stat.read().rsplit(')', 1)[1].split()
            total += (int(fields[11]) + int(fields[12])) / ticks
    except (OSError, AttributeError, IndexError, ValueError):
        return float('nan')
    return total


def _cpu_profile(grasps, jobs):
    """CPU seconds of one serial and one pooled evaluation (parent and workers apart).

    CPU time barely depends on what else runs, so ``jobs * serial / (parent + workers)``, capped by
    the parent's own time, projects the speedup on an otherwise idle machine.
    """
    start = time.process_time()
    evaluate_batch(grasps, jobs=1)
    serial = time.process_time() - start
    workers = _pool_cpu_seconds(jobs)
    start = time.process_time()
    evaluate_batch(grasps, jobs=jobs)
    parent = time.process_time() - start
    workers = _pool_cpu_seconds(jobs) - workers
    projected = serial / max((parent + workers) / jobs, parent)
    return serial, parent, workers, projected


def _best_of(repeats, func):
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        func()
        best = min(best, time.perf_counter() - start)
    return best


def _measure(n_contacts, count, jobs, repeats, rng):
    grasps = [random_grasp(n_contacts, rng) for _ in range(count)]
    wrenches = [primitive_wrenches(g['points'], g['normals'], g['center'], g['distance_max'])
                for g in grasps]
    parallel.run(grasps[:PARALLEL_MIN], jobs)          # start the pool outside the timings
    stages = {
        'hull': lambda: [ConvexHull(w) for w in wrenches],
        'fast': lambda: [ConvexHull(w, qhull_options=FAST_OPTIONS) for w in wrenches],
        'one': lambda: evaluate_batch(grasps, jobs=1),
        'many': lambda: evaluate_batch(grasps, jobs=jobs),
    }
    # Interleaved repeats, best of each: bursts of other load hit every stage alike.
    best = dict.fromkeys(stages, np.inf)
    ceiling = 0.0
    for _ in range(repeats):
        for name, func in stages.items():
            best[name] = min(best[name], _best_of(1, func))
        ceiling = max(ceiling, machine_ceiling(jobs))
    hull, fast, one, many = best['hull'], best['fast'], best['one'], best['many']
    cpu_serial, cpu_parent, cpu_workers, projected = _cpu_profile(grasps, jobs)
    return {'contacts': n_contacts, 'grasps': count, 'hull_s': hull, 'hull_fast_s': fast,
            'one_core_s': one, 'all_cores_s': many,
            'hull_per_s': count / hull, 'one_core_per_s': count / one,
            'all_cores_per_s': count / many, 'ratio': one / hull, 'ratio_fast_hull': one / fast,
            'speedup': one / many, 'machine_ceiling': ceiling, 'cpu_serial_s': cpu_serial,
            'cpu_parent_s': cpu_parent, 'cpu_workers_s': cpu_workers,
            'projected_idle_speedup': projected}


def run(args):
    """Entry point of ``graspq bench metrics``; returns 0 when every target is met, 1 otherwise."""
    jobs = os.cpu_count() or 1
    budget = args.seconds or 1.5
    rng = np.random.default_rng(0)
    rows = []
    for n in CONTACT_COUNTS:
        # Size the batch so that one one-core evaluation takes about ``budget`` seconds.
        probe = [random_grasp(n, rng) for _ in range(30)]
        per_grasp = _best_of(2, lambda probe=probe: evaluate_batch(probe, jobs=1)) / len(probe)
        count = int(max(200, budget / per_grasp))
        rows.append(_measure(n, count, jobs, 3, rng))
        print(f'bench metrics: {n} contacts done', file=sys.stderr)
    ok = all(r['ratio'] <= RATIO_TARGET for r in rows) and (
        jobs < 2 or all(r['speedup'] >= SPEEDUP_TARGET for r in rows))
    load = os.getloadavg()[0] if hasattr(os, 'getloadavg') else float('nan')
    if args.json:
        json.dump({'cores': jobs, 'load_average_1min': load, 'ratio_target': RATIO_TARGET,
                   'speedup_target': SPEEDUP_TARGET, 'targets_met': ok, 'rows': rows},
                  sys.stdout, indent=2)
        sys.stdout.write('\n')
        return 0 if ok else 1
    print(f'graspq bench metrics: {jobs} cores, 1-min load average {load:.2f} at the end')
    print(f'{"contacts":>8} {"grasps":>7} {"hull/s":>8} {"1 core/s":>9} {"all/s":>8} '
          f'{"ratio":>6} {"vs Q0":>6} {"speedup":>8} {"ceiling":>8} {"idle*":>6}')
    for r in rows:
        print(f'{r["contacts"]:>8} {r["grasps"]:>7} {r["hull_per_s"]:>8.0f} '
              f'{r["one_core_per_s"]:>9.0f} {r["all_cores_per_s"]:>8.0f} {r["ratio"]:>6.3f} '
              f'{r["ratio_fast_hull"]:>6.3f} {r["speedup"]:>7.2f}x {r["machine_ceiling"]:>7.2f}x '
              f'{r["projected_idle_speedup"]:>5.2f}x')
    print(f'ratio = one-core ten-metric time / bare scipy ConvexHull (default options) time, '
          f'target <= {RATIO_TARGET};')
    print(f'vs Q0 = the same against a bare ConvexHull with the options graspq uses '
          f'({FAST_OPTIONS!r});')
    print(f'speedup = one core / all cores with a warm pool, target >= {SPEEDUP_TARGET}; '
          f'ceiling = the speedup of a pure-Python loop on the same pool right after, i.e. what '
          f'the other processes on the machine leave;')
    print('idle* = projected from CPU seconds (serial vs parent + workers), not measured: '
          'the speedup an otherwise idle machine would give')
    print('targets met' if ok else 'targets NOT met')
    return 0 if ok else 1
