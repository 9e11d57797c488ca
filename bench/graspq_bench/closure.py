"""``graspq bench closure``: closed candidates per second on one core.

Without options: Barrett and SDH on the bottle, target at least 50 candidates per second per
core, two figures each:

* ``graspq generate`` (the path users run: :func:`graspq_core.candidate_table.generate_table`,
  one job): loading the object and hand, the resting pose, generating the candidates for it,
  closing, metrics and the CSV, in a fresh cache folder (cold: the collision geometry and the
  closure world are made in the timed call), ``--candidates`` candidates;
* the bare loop: candidates generated once (untimed), then ``close_candidate`` in resting pose
  0 until the time budget runs out, the first closing (world creation) untimed: the closing
  alone.

``--faces 320,5000,80000``: closure cost against mesh detail (issue 16). For each face count, a
sphere of radius 4 cm (the icosphere with the nearest face count) and, with ``--scan``, the
scan-like bottle of :func:`graspq_core.objects.scans.scan_mesh`; Barrett, ``--candidates``
candidates (seed 0), closed on one core:

* ``detailed``: on the full mesh (what the closure did before the collision geometry: every
  mesh loaded as it is);
* ``simplified``: on the bounded collision geometry (:mod:`graspq_core.objects.collision`),
  contacts projected onto the original mesh;
* the one-off cost of building the collision geometry (in a fresh cache directory);
* per metric, how far the simplified closure's metrics are from the detailed closure's for the
  candidates both close (normalised values, median / p90 / max of the absolute difference), and
  how often statuses and force closure agree;
* ``graspq generate`` on the mesh saved as an OBJ file, cold (a fresh cache folder: collision
  geometry, resting poses, the closure world, candidates, closures, metrics and CSV all in the
  timed call; one job), ``--candidates`` candidates: the rate a user meets with a new mesh.

Targets: the simplified loop rate, and the cold ``graspq generate`` rate, on the largest mesh
within 1.25 x of those on the smallest sphere.
"""

import json
import os
import tempfile
import time

import numpy as np

TARGET = 50.0
FLAT_TARGET = 1.25


def add_arguments(p):
    p.add_argument('--faces', default='', help='comma-separated face counts: the mesh-detail '
                                               'benchmark (e.g. 320,5000,80000)')
    p.add_argument('--candidates', type=int, default=60,
                   help='candidates per mesh (--faces) and per graspq generate call')
    p.add_argument('--repeat', type=int, default=2, help='timed passes, best kept (--faces)')
    p.add_argument('--scan', action='store_true', help='also the scan-like bottle (--faces)')


def measure_generate(object_spec, hand_name, n_candidates):
    """``graspq generate`` (one job) in a fresh cache and output folder: dict generated,
    closed, elapsed_s (the whole call), per_second (closed / elapsed)."""
    from graspq_core.candidate_table import generate_table
    previous = os.environ.get('GRASPQ_CACHE')
    with tempfile.TemporaryDirectory() as tmp:
        os.environ['GRASPQ_CACHE'] = os.path.join(tmp, 'cache')
        try:
            summary = generate_table(object_spec, hand_name, os.path.join(tmp, 'out'),
                                     max_candidates=n_candidates, jobs=1, progress=False)
        finally:
            if previous is None:
                os.environ.pop('GRASPQ_CACHE')
            else:
                os.environ['GRASPQ_CACHE'] = previous
    return {'generated': summary['generated'], 'closed': summary['closed'],
            'elapsed_s': summary['elapsed_s'],
            'per_second': summary['closed'] / summary['elapsed_s']}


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


def _model(mesh, name, exact):
    from graspq_core.objects import make_object
    from graspq_core.objects.collision import CollisionSettings
    obj = make_object(mesh, mass=0.1, id=name)
    if exact:   # every mesh as it is: the closure before collision geometry
        obj.collision_settings = CollisionSettings(max_faces=10 ** 9)
    return obj


def _close_all(obj, hand, cands):
    from graspq_core.closure import close_candidate
    start = time.perf_counter()
    results = [close_candidate(obj, hand, c) for c in cands]
    return len(cands) / (time.perf_counter() - start), results


def _differences(detailed, simplified):
    from graspq_core.constants import METRIC_NAMES
    both = [(a, b) for a, b in zip(detailed, simplified)
            if a.metrics is not None and b.metrics is not None]
    out = {'candidates': len(detailed), 'both_with_metrics': len(both),
           'status_agreement': float(np.mean([a.status == b.status
                                              for a, b in zip(detailed, simplified)])),
           'force_closure_agreement': float(np.mean(
               [a.metrics.force_closure == b.metrics.force_closure for a, b in both]))
           if both else float('nan'), 'metrics': {}}
    for m, name in enumerate(METRIC_NAMES):
        diff = np.array([abs(a.metrics.normalized_values[m] - b.metrics.normalized_values[m])
                         for a, b in both])
        diff = diff[np.isfinite(diff)]
        out['metrics'][name] = ({'n': int(len(diff)), 'median': float(np.median(diff)),
                                 'p90': float(np.percentile(diff, 90)),
                                 'max': float(diff.max())} if len(diff) else {'n': 0})
    return out


def measure_detail(mesh, name, hand, n_candidates, repeat):
    """Detailed vs simplified closure of one mesh (see the module docstring)."""
    from graspq_core.candidates import CandidateParams, generate_candidates
    from graspq_core.closure import close_candidate
    from graspq_core.objects import collision
    previous = os.environ.get('GRASPQ_CACHE')
    with tempfile.TemporaryDirectory() as tmp:      # the one-off build, from a cold cache
        os.environ['GRASPQ_CACHE'] = tmp
        start = time.perf_counter()
        geometry = collision.collision_geometry(mesh)
        build_s = time.perf_counter() - start
        if previous is None:
            os.environ.pop('GRASPQ_CACHE')
        else:
            os.environ['GRASPQ_CACHE'] = previous
    simplified_obj, detailed_obj = _model(mesh, name, False), _model(mesh, name, True)
    start = time.perf_counter()
    cands = generate_candidates(simplified_obj, hand, CandidateParams(max_candidates=n_candidates),
                                seed=0)
    generate_s = time.perf_counter() - start
    rates = {'detailed': [], 'simplified': []}
    results = {}
    first = {}
    for kind, obj in (('simplified', simplified_obj), ('detailed', detailed_obj)):
        start = time.perf_counter()
        close_candidate(obj, hand, cands[0])       # loads the mesh in this process's scene
        first[kind] = time.perf_counter() - start
    for _ in range(repeat):                        # interleaved: load bursts hit both alike
        for kind, obj in (('simplified', simplified_obj), ('detailed', detailed_obj)):
            rate, results[kind] = _close_all(obj, hand, cands)
            rates[kind].append(rate)
    statuses = {k: dict(sorted(_count(r.status for r in v).items())) for k, v in results.items()}
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, f'{name}.obj')
        mesh.export(path)
        generate = measure_generate({'name': path, 'mass': 0.1}, hand.name, n_candidates)
    return {'mesh': name, 'generate_cold': generate, 'faces': int(len(mesh.faces)),
            'static_faces': int(geometry.info['static']['faces']),
            'static_deviation_mm': 1e3 * geometry.deviation,
            'parts': geometry.info['parts'], 'build_s': build_s, 'generate_s': generate_s,
            'first_closing_s': first, 'candidates': len(cands),
            'detailed_per_s': max(rates['detailed']),
            'simplified_per_s': max(rates['simplified']), 'rates': rates,
            'statuses': statuses,
            'differences': _differences(results['detailed'], results['simplified'])}


def _count(items):
    out = {}
    for item in items:
        out[item] = out.get(item, 0) + 1
    return out


def run_faces(args):
    from graspq_core.hands import load_hand
    from graspq_core.objects.scans import detailed_sphere, scan_mesh
    hand = load_hand('barrett')
    faces = [int(f) for f in args.faces.split(',') if f.strip()]
    meshes = [(f'sphere_{len(detailed_sphere(f).faces)}', detailed_sphere(f)) for f in faces]
    if args.scan:
        meshes.append(('scan_bottle', scan_mesh('bottle', faces=max(faces))))
    rows = [measure_detail(m, name, hand, args.candidates, args.repeat) for name, m in meshes]
    spheres = [r for r in rows if r['mesh'].startswith('sphere')]
    ratio = spheres[0]['simplified_per_s'] / spheres[-1]['simplified_per_s']
    generate_ratio = (spheres[0]['generate_cold']['per_second']
                      / spheres[-1]['generate_cold']['per_second'])
    out = {'bench': 'closure_faces', 'hand': 'barrett', 'rows': rows,
           'flat_ratio': ratio, 'generate_cold_ratio': generate_ratio,
           'flat_target': FLAT_TARGET,
           'targets_met': ratio <= FLAT_TARGET and generate_ratio <= FLAT_TARGET,
           'load_average_1min': os.getloadavg()[0],
           'includes': 'loop rates: closings only (candidates generated once, resting pose 0, '
                       'first closing untimed); generate_cold: the whole graspq generate call in '
                       'a fresh cache (collision geometry, resting poses, world, candidates, '
                       'closures, metrics, CSV)',
           'leaves_out': 'loop rates: collision geometry, resting poses, world creation, CSV '
                         '(the one-off build is reported as build_s)'}
    if args.json:
        print(json.dumps(out))
        return 0 if out['targets_met'] else 1
    print(f'graspq bench closure --faces: Barrett, {args.candidates} candidates per mesh, one '
          f'core, best of {args.repeat}; 1-min load {out["load_average_1min"]:.1f}')
    print(f'{"mesh":<14} {"faces":>6} {"static":>6} {"dev mm":>6} {"build s":>7} '
          f'{"detailed/s":>10} {"simplified/s":>12} {"generate cold/s":>15} '
          f'{"statuses (simplified)"}')
    for r in rows:
        print(f'{r["mesh"]:<14} {r["faces"]:>6} {r["static_faces"]:>6} '
              f'{r["static_deviation_mm"]:>6.2f} {r["build_s"]:>7.2f} {r["detailed_per_s"]:>10.1f} '
              f'{r["simplified_per_s"]:>12.1f} {r["generate_cold"]["per_second"]:>15.1f} '
              f'{r["statuses"]["simplified"]}')
    print(f'flat: loop rate on {spheres[0]["mesh"]} / on {spheres[-1]["mesh"]} = {ratio:.2f}, '
          f'cold graspq generate {generate_ratio:.2f} (target <= {FLAT_TARGET}): '
          f'{"ok" if out["targets_met"] else "NOT met"}')
    print(f'includes: {out["includes"]}; leaves out: {out["leaves_out"]}')
    print('detailed vs simplified, normalised metrics |difference| median / p90 / max:')
    for r in rows:
        d = r['differences']
        cells = ', '.join(f'{k} {v["median"]:.3f}/{v["p90"]:.3f}/{v["max"]:.3f}'
                          for k, v in d['metrics'].items() if v['n'])
        print(f'  {r["mesh"]}: {d["both_with_metrics"]} of {d["candidates"]} compared, status '
              f'agreement {d["status_agreement"]:.2f}, FC agreement '
              f'{d["force_closure_agreement"]:.2f}; {cells}')
    return 0 if out['targets_met'] else 1


def run(args):
    if getattr(args, 'faces', ''):
        return run_faces(args)
    seconds = args.seconds or 10.0
    rows = []
    for name in ('barrett', 'sdh'):
        row = measure(name, seconds=seconds)
        row['generate'] = measure_generate({'name': 'bottle'}, name, args.candidates)
        rows.append(row)
    out = {'bench': 'closure', 'results': rows, 'target': TARGET,
           'load_average_1min': os.getloadavg()[0],
           'includes': 'generate: the whole graspq generate call (one job, fresh cache: object, '
                       'resting pose, candidates, world, closures, metrics, CSV); loop: '
                       'close_candidate calls in resting pose 0',
           'leaves_out': 'loop: candidate generation and the first closing (world creation); '
                         'both: worker processes (one job)'}
    if args.json:
        print(json.dumps(out))
        return 0
    print(f'graspq bench closure: bottle, one core; 1-min load {out["load_average_1min"]:.1f}')
    for r in rows:
        g = r['generate']
        mark = 'ok' if g['per_second'] >= TARGET else 'BELOW TARGET'
        print(f'closure {r["hand"]:<8}: graspq generate {g["per_second"]:6.1f} candidates/s/core '
              f'({g["closed"]} in {g["elapsed_s"]:.1f} s, cold) target {TARGET:.0f}: {mark}; bare '
              f'loop {r["per_second"]:6.1f}/s ({r["candidates"]} in {r["seconds"]:.1f} s, mean '
              f'{r["mean_steps"]} steps, {r["statuses"]})')
    print(f'includes: {out["includes"]}; leaves out: {out["leaves_out"]}')
    return 0
