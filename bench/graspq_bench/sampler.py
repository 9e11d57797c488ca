"""``graspq bench sampler``: the table sampler against the thesis's, side by side in one run.

For every object (default: every built-in), its ``--orientations`` likeliest resting poses and
both hands, each sampler generates ``--candidates`` candidates the way the ranking does
(:meth:`GraspPipeline.generate_counted` with the object resting on the executor's table: the
thesis's candidates from under the table left out, the table sampler's built above it) and every
one is closed with the one closing model. Figures per case, then per sampler and hand:

* ``closing``: share of the generated candidates that reach the closing without a collision (the
  support filter's drops and the closure's ``in_collision`` both count against it);
* ``touch``: share of those closings that touch the object; ``fc``: share of the touching ones
  in force closure;
* ``palm+prox``: share of the contacts on the palm or a proximal link (not a distal one);
* ``reachable``: closings with metrics whose closed-from pose the executor's arm reaches (IK of
  pre-grasp, grasp and lift, robot clear of the table): the candidates a ranking can hand out;
* ``ceiling``: the best of ``--execute`` reachable candidates (a seeded random subset) executed
  ``--tries`` times with the lift protocol under the default noise; a case meets the target when
  it holds >= 4 of 5;
* ``cost``: wall seconds to generate and close the case's candidates in this process (one core;
  the first case of a hand and object is cold: its collision geometry, resting poses and the
  table sampler's pre-grasp shapes are built then).

Writes ``sampler.md``, ``sampler.json`` and ``sampler.png`` under ``--out``.
"""

import json
import os
import time
from collections import Counter

import numpy as np


#: What the figures include and leave out (printed by ``graspq bench``, kept in
#: results.md).
SCOPE = {
    'includes': ('generation and closing of both samplers in this process (first case of an '
                 'object cold), reachability, executed ceilings'),
    'leaves_out': ("the ranking's prediction")}

SAMPLERS = ('table', 'thesis')


def add_arguments(p):
    p.add_argument('--objects', default='all', help="comma-separated ids or mesh paths, or 'all'")
    p.add_argument('--hands', default='barrett,sdh')
    p.add_argument('--orientations', type=int, default=2, help='likeliest resting poses')
    p.add_argument('--candidates', type=int, default=200, help='generated per case and sampler')
    p.add_argument('--execute', type=int, default=6,
                   help='reachable candidates executed per case for the ceiling (0: none)')
    p.add_argument('--tries', type=int, default=5, help='tries per executed candidate')
    p.add_argument('--samplers', default=','.join(SAMPLERS))
    p.add_argument('--mass', type=float, default=None, help='kg, for mesh paths')
    p.add_argument('--density', type=float, default=None, help='kg/m^3, for mesh paths')
    p.add_argument('--seed', type=int, default=0)
    p.add_argument('--jobs', type=int, default=None, help='worker processes for the tries')
    p.add_argument('--out', default='bench/sampler', help='folder for sampler.md/json/png')


def _link_kind(hand, link):
    if link == hand.root_link:
        return 'palm'
    for chain in hand.fingers.values():
        if link in chain:
            return 'distal' if link == chain[-1] else 'proximal'
    return 'palm'


def _case(pipeline, object_id, hand_name, orientation, sampler, args):
    """The figures of one (object, hand, resting pose, sampler) case and its executable set."""
    from graspq_core.candidates import CandidateParams
    from graspq_core.closure import close_candidate
    from graspq_core.ranking import executable
    from graspq_core.types import Pose
    pipeline.candidate_params = CandidateParams(sampler=sampler)
    obj, hand = pipeline.object(object_id), pipeline.hand(hand_name)
    start = time.perf_counter()
    with pipeline.reachability(object_id, hand_name) as checker:
        pose = Pose.from_matrix(checker.world.resting_pose(orientation), 'world')
    candidates, below = pipeline.generate_counted(object_id, hand_name, args.candidates,
                                                  args.seed, pose)
    generate_s = time.perf_counter() - start
    start = time.perf_counter()
    closures = [close_candidate(obj, hand, c, orientation) for c in candidates]
    close_s = time.perf_counter() - start
    statuses = Counter(r.status for r in closures)
    generated = len(candidates) + below
    reached = len(candidates) - statuses['in_collision']
    touching = [(c, r) for c, r in zip(candidates, closures) if r.status == 'ok']
    fc = sum(1 for _, r in touching if r.metrics is not None and r.metrics.force_closure)
    kinds = Counter(_link_kind(hand, ct.link) for _, r in touching for ct in r.grasp.contacts)
    reachable = []
    with pipeline.reachability(object_id, hand_name) as checker:
        for c, r in touching:
            if r.metrics is None:
                continue
            move = executable(c, r)
            if checker.check(move, pose.matrix()).reason == 'ok':
                reachable.append(move)
    contacts = sum(kinds.values())
    return {'object': object_id, 'hand': hand_name, 'orientation': orientation,
            'sampler': sampler, 'generated': generated, 'below_support': below,
            'in_collision': statuses['in_collision'], 'closing': reached / max(generated, 1),
            'touch': len(touching) / max(reached, 1), 'fc': fc / max(len(touching), 1),
            'palm_prox': (kinds['palm'] + kinds['proximal']) / contacts if contacts else 0.0,
            'contacts': dict(kinds), 'reachable': len(reachable),
            'generate_s': generate_s, 'close_s': close_s}, reachable


def _tries(task):
    """Tries of one candidate; runs in a worker."""
    from graspq_core.execution.protocol import run_try
    from graspq_core.execution.worker import cached_world
    world, kin = cached_world(task['object'], task['hand'])
    scores = []
    for k in range(task['tries']):
        rng = np.random.default_rng([task['seed'], k, task['index']])
        scores.append(run_try(world, kin, task['candidate'], task['orientation'], rng, k,
                              record_stream=False).record.score)
    return {'case': task['case'], 'held': scores.count('SUCCESS') / len(scores)}


def _summary(cases):
    out = {}
    for key in sorted({(c['sampler'], c['hand']) for c in cases}):
        rows = [c for c in cases if (c['sampler'], c['hand']) == key]
        ceilings = [c['ceiling'] for c in rows if c.get('ceiling') is not None]
        out[f'{key[0]} / {key[1]}'] = {
            'cases': len(rows),
            'coverage': float(np.mean([c['reachable'] >= 20 for c in rows])),
            'min_reachable': int(min(c['reachable'] for c in rows)),
            'closing': float(np.mean([c['closing'] for c in rows])),
            'touch': float(np.mean([c['touch'] for c in rows])),
            'fc': float(np.mean([c['fc'] for c in rows])),
            'palm_prox': float(np.mean([c['palm_prox'] for c in rows])),
            'ceiling_met': float(np.mean([v >= 0.8 for v in ceilings])) if ceilings else None,
            'cost_s': float(np.sum([c['generate_s'] + c['close_s'] for c in rows]))}
    return out


def _plot(summary, path):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    keys = ['coverage', 'closing', 'touch', 'fc', 'palm_prox', 'ceiling_met']
    fig = Figure(figsize=(9, 3.8))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    x = np.arange(len(keys))
    width = 0.8 / max(len(summary), 1)
    for i, (name, row) in enumerate(summary.items()):
        ax.bar(x + (i - (len(summary) - 1) / 2) * width,
               [row[k] if row[k] is not None else 0.0 for k in keys], width, label=name)
    ax.set_xticks(x, keys)
    ax.set_ylim(0, 1)
    ax.set_title('Candidate samplers on the table (graspq bench sampler)')
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def run(args):
    from graspq_core.engine import LocalEngine, progress
    from graspq_core.errors import InputError
    from graspq_core.objects import BUILTINS, load_object
    from graspq_core.ranking import GraspPipeline
    samplers = [s for s in args.samplers.split(',') if s]
    if set(samplers) - set(SAMPLERS) or not samplers:
        raise InputError(f'--samplers takes {", ".join(SAMPLERS)}')
    if args.candidates < 1 or args.orientations < 1 or args.tries < 1 or args.execute < 0:
        raise InputError('--candidates, --orientations and --tries must be >= 1')
    objects = list(BUILTINS) if args.objects == 'all' else \
        [o for o in args.objects.split(',') if o]
    hands = [h for h in args.hands.split(',') if h]
    pipeline = GraspPipeline(tables=False)
    for object_id in objects:
        if object_id not in BUILTINS:
            pipeline.register_object(object_id, load_object(
                object_id, **{k: v for k, v in (('mass', args.mass), ('density', args.density))
                              if v is not None}))
    rng = np.random.default_rng(args.seed)
    start = time.perf_counter()
    cases, tasks = [], []
    todo = [(o, h, k, s) for o in objects for h in hands
            for k in range(min(args.orientations, len(pipeline.object(o).stable_poses())))
            for s in samplers]
    with progress(len(todo), 'sampler cases', 'case') as bar:
        for object_id, hand, orientation, sampler in todo:
            case, reachable = _case(pipeline, object_id, hand, orientation, sampler, args)
            picked = rng.permutation(len(reachable))[:args.execute]
            for index in picked:
                tasks.append({'case': len(cases), 'index': int(index),
                              'candidate': reachable[index], 'object': dict(
                                  {'name': object_id}, **({} if object_id in BUILTINS else {
                                      k: v for k, v in (('mass', args.mass),
                                                        ('density', args.density))
                                      if v is not None})),
                              'hand': hand, 'orientation': orientation, 'tries': args.tries,
                              'seed': args.seed})
            case['executed'] = len(picked)
            cases.append(case)
            bar.update(1)
    held = {}
    if tasks:
        with LocalEngine(args.jobs) as engine, progress(len(tasks), 'ceiling', 'cand') as bar:
            for _, result in engine.as_completed(_tries, tasks):
                held.setdefault(result['case'], []).append(result['held'])
                bar.update(1)
    for i, case in enumerate(cases):
        case['ceiling'] = max(held[i]) if i in held else None
    summary = _summary(cases)
    figures = {'objects': objects, 'hands': hands, 'orientations': args.orientations,
               'candidates': args.candidates, 'executed_per_case': args.execute,
               'tries': args.tries, 'summary': summary,
               'elapsed_s': time.perf_counter() - start,
               'load_average': os.getloadavg(), 'cases': cases}
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, 'sampler.json'), 'w') as f:
        json.dump(figures, f, indent=1, default=float)
    _plot(summary, os.path.join(args.out, 'sampler.png'))
    text = _markdown(figures)
    with open(os.path.join(args.out, 'sampler.md'), 'w') as f:
        f.write(text)
    print(json.dumps({k: v for k, v in figures.items() if k != 'cases'}, default=float)
          if getattr(args, 'json', False) else text)
    return 0


def _markdown(figures):
    lines = ['# Candidate samplers (`graspq bench sampler`)', '',
             f"{len(figures['objects'])} objects x {len(figures['hands'])} hands x "
             f"{figures['orientations']} resting poses, {figures['candidates']} candidates per "
             f"case and sampler; ceiling over {figures['executed_per_case']} reachable candidates "
             f"x {figures['tries']} tries; {figures['elapsed_s']:.0f} s, load average "
             f"{figures['load_average'][0]:.1f}.", '',
             '| sampler / hand | cases | >= 20 reachable | min reachable | closing | touch | '
             'fc | palm+prox | ceiling >= 4/5 | generate + close, s |',
             '| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |']
    for name, r in figures['summary'].items():
        ceiling = '-' if r['ceiling_met'] is None else f"{r['ceiling_met']:.2f}"
        lines.append(f"| {name} | {r['cases']} | {r['coverage']:.2f} | {r['min_reachable']} | "
                     f"{r['closing']:.2f} | {r['touch']:.2f} | {r['fc']:.2f} | "
                     f"{r['palm_prox']:.2f} | {ceiling} | {r['cost_s']:.0f} |")
    lines += ['', '| object | hand | pose | sampler | reachable | closing | touch | fc | '
              'palm+prox | ceiling |', '| --- | --- | --- | --- | --- | --- | --- | --- | --- | '
              '--- |']
    for c in figures['cases']:
        ceiling = '-' if c['ceiling'] is None else f"{c['ceiling']:.1f}"
        lines.append(f"| {c['object']} | {c['hand']} | {c['orientation']} | {c['sampler']} | "
                     f"{c['reachable']} | {c['closing']:.2f} | {c['touch']:.2f} | "
                     f"{c['fc']:.2f} | {c['palm_prox']:.2f} | {ceiling} |")
    return '\n'.join(lines) + '\n'
