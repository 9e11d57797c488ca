"""``graspq bench ranking``: how often the grasp the ranking puts first actually holds.

For each held-out object (default: the shipped model's test objects), hand and resting pose, the
object rests on the executor's table and "rank grasps for object" runs as the service does
(:meth:`GraspPipeline.rank_detailed`: generate, close, keep what the arm reaches, predict). Every
reachable candidate (at most ``--max-feasible``, a random subset when there are more) is then
executed ``--tries`` times with the lift protocol under the default noise, so that all orderings
are scored on the same tries:

* the shipped model (``p_success``), QC1 (epsilon), the mean of the ten normalised metrics, the
  physics metric (success rate of ``--physics-n`` perturbed simulations, Kappler et al.) and
  random feasible selection (the mean over the candidates);
* the ceiling: the best candidate found by this exhaustive execution;
* with ``--compare``, other models' orderings of the same candidates (``model:<dir name>``).

Top-1 is the success rate of the first candidate's tries, top-5 the mean over the first five.
A try that is not valid (the arm cannot start it under noise) counts as not held: the user who
executes rank 1 gets nothing from it. Writes ``ranking.md``, ``ranking.json`` and
``ranking.png`` under ``--out``.
"""

import json
import os
import time

import numpy as np


#: What the figures include and leave out (printed by ``graspq bench``, kept in
#: results.md).
SCOPE = {
    'includes': ('GraspPipeline.rank_detailed on held-out objects, then every reachable '
                 'candidate executed under noise'),
    'leaves_out': ('the ROS services')}

ORDERINGS = ('model', 'QC1', 'mean_normalised', 'physics', 'random', 'ceiling')


def add_arguments(p):
    p.add_argument('--objects', default='', help="comma-separated ids ('' = the shipped "
                   "model's held-out test objects)")
    p.add_argument('--hands', default='barrett,sdh')
    p.add_argument('--orientations', type=int, default=1, help='most probable resting poses')
    p.add_argument('--variant', default='light', help='object weight variant')
    p.add_argument('--candidates', type=int, default=150, help='generated per object and hand')
    p.add_argument('--max-feasible', type=int, default=20,
                   help='reachable candidates executed per case (random subset beyond)')
    p.add_argument('--tries', type=int, default=5, help='tries per candidate')
    p.add_argument('--physics-n', type=int, default=30,
                   help='perturbed simulations of the physics metric (0: skip it)')
    p.add_argument('--model', default='', help="model directory ('' = shipped default)")
    p.add_argument('--compare', default='',
                   help='comma-separated model directories whose orderings of the same '
                        'candidates are scored on the same tries')
    p.add_argument('--seed', type=int, default=0)
    p.add_argument('--jobs', type=int, default=None)
    p.add_argument('--out', default='bench/ranking', help='folder for ranking.md/json/png')


def _execute(task):
    """Tries (and the physics metric) of one reachable candidate; runs in a worker."""
    from graspq_core.execution.physics_metric import physics_rate
    from graspq_core.execution.protocol import run_try
    from graspq_core.execution.worker import cached_world
    world, kin = cached_world({'name': task['object'], 'variant': task['variant']},
                              task['hand'])
    scores = []
    for k in range(task['tries']):
        rng = np.random.default_rng([task['seed'], k, task['index']])
        record = run_try(world, kin, task['candidate'], task['orientation'], rng, k,
                         record_stream=False).record
        scores.append(record.score)
    physics, physics_s = float('nan'), 0.0
    if task['physics_n'] > 0:
        physics, _, physics_s = physics_rate(world, kin, task['candidate'], task['physics_n'],
                                             task['orientation'], seed=task['seed'] + 7919)
    return {'case': task['case'], 'index': task['index'], 'scores': scores,
            'physics': physics, 'physics_s': physics_s}


def _cases(args, predictor, rng, compare=()):
    """Rank every (object, hand, pose) case; returns the cases and the execution tasks."""
    from graspq_core.objects import load_object
    from graspq_core.ranking import GraspPipeline
    from graspq_core.types import Pose
    pipeline = GraspPipeline(tables=False)
    cases, tasks = [], []
    for object_id in args.object_list:
        mass = load_object(object_id, variant=args.variant).mass
        for hand in args.hand_list:
            with pipeline.reachability(object_id, hand) as checker:
                poses = [Pose.from_matrix(checker.world.resting_pose(o), 'world')
                         for o in range(args.orientations)]
            for o, pose in enumerate(poses):
                start = time.perf_counter()
                ranking = pipeline.rank_detailed(object_id, hand, predictor, 1 << 30, 0.0,
                                                 args.candidates, args.seed, pose, mass)
                seconds = time.perf_counter() - start
                ranked = list(ranking.ranked)
                if len(ranked) > args.max_feasible:
                    keep = sorted(rng.choice(len(ranked), args.max_feasible, replace=False))
                    ranked = [ranked[i] for i in keep]   # still in predicted order
                case = {'object': object_id, 'hand': hand, 'orientation': o,
                        'n_candidates': ranking.n_candidates, 'n_reachable': ranking.n_evaluated,
                        'dropped': ranking.dropped,
                        'rank_s_per_candidate': seconds / max(ranking.n_candidates, 1),
                        'grasps': [{'candidate_id': g.candidate.id,
                                    'p_success': g.prediction['success_probability'],
                                    'QC1': g.closure.metrics.raw['QC1'],
                                    'mean_normalised': float(np.nanmean(
                                        list(g.closure.metrics.normalized.values())))}
                                   for g in ranked]}
                rows = [{**g.closure.metrics.raw, 'force_closure': g.closure.metrics.force_closure,
                         **ranking.context} for g in ranked]
                for name, other in compare:
                    for grasp, p in zip(case['grasps'], pipeline.predict(other, rows)):
                        grasp[name] = p['success_probability']
                for i, g in enumerate(ranked):
                    tasks.append({'case': len(cases), 'index': i, 'candidate': g.candidate,
                                  'object': object_id, 'hand': hand, 'orientation': o,
                                  'variant': args.variant, 'tries': args.tries,
                                  'physics_n': args.physics_n, 'seed': args.seed})
                cases.append(case)
    return cases, tasks


def _top(rates, order, k):
    return float(np.mean([rates[i] for i in order[:k]])) if order else float('nan')


def score_case(case):
    """Top-1 / top-5 executed success of every ordering of one case (dict ordering -> (t1, t5))."""
    grasps = case['grasps']
    rates = [g['success'] for g in grasps]
    n = len(grasps)
    if not n:
        return {}

    def by(key):
        return sorted(range(n), key=lambda i: -np.nan_to_num(grasps[i][key], nan=-1.0))

    out = {'model': list(range(n)), 'QC1': by('QC1'), 'mean_normalised': by('mean_normalised'),
           'physics': by('physics'), 'ceiling': by('success')}
    out.update({key: by(key) for key in grasps[0] if key.startswith('model:')})
    scores = {name: (_top(rates, order, 1), _top(rates, order, 5)) for name, order in out.items()}
    scores['random'] = (float(np.mean(rates)), float(np.mean(rates)))
    return scores


def _plot(summary, path):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    names = list(summary)
    fig = Figure(figsize=(7, 3.5))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    x = np.arange(len(names))
    ax.bar(x - 0.2, [summary[n]['top1'] for n in names], 0.4, label='top-1')
    ax.bar(x + 0.2, [summary[n]['top5'] for n in names], 0.4, label='top-5')
    ax.set_xticks(x, names)
    ax.set_ylim(0, 1)
    ax.set_ylabel('executed success rate')
    ax.set_title('Ranking quality on held-out objects')
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def run(args):
    from graspq_core.engine import LocalEngine, progress
    from graspq_core.errors import InputError
    from graspq_core.learning import load_default_predictor, load_model
    if args.tries < 1 or args.max_feasible < 1 or args.candidates < 1 or args.orientations < 1:
        raise InputError('--tries, --max-feasible, --candidates and --orientations must be >= 1')
    predictor = load_model(args.model) if args.model else load_default_predictor()
    compare = [(f"model:{os.path.basename(os.path.normpath(d))}", load_model(d))
               for d in args.compare.split(',') if d]
    card = getattr(predictor, 'card_', None) or {}
    test_objects = (card.get('split') or {}).get('test_objects') or ['bottle']
    args.object_list = [o for o in args.objects.split(',') if o] or list(test_objects)
    args.hand_list = [h for h in args.hands.split(',') if h]
    rng = np.random.default_rng(args.seed)
    start = time.perf_counter()
    cases, tasks = _cases(args, predictor, rng, compare)
    with LocalEngine(args.jobs) as engine, progress(len(tasks), 'ranking', 'cand') as bar:
        for _, result in engine.as_completed(_execute, tasks):
            grasp = cases[result['case']]['grasps'][result['index']]
            grasp['scores'] = result['scores']
            grasp['success'] = result['scores'].count('SUCCESS') / len(result['scores'])
            grasp['not_valid'] = result['scores'].count('UNKNOWN') / len(result['scores'])
            grasp['physics'], grasp['physics_s'] = result['physics'], result['physics_s']
            bar.update(1)
    per_case = [score_case(c) for c in cases]
    scored = [s for s in per_case if s]
    names = list(ORDERINGS[:1]) + [name for name, _ in compare] + list(ORDERINGS[1:])
    summary = {name: {'top1': float(np.mean([s[name][0] for s in scored])),
                      'top5': float(np.mean([s[name][1] for s in scored]))}
               for name in names if scored}
    if args.physics_n <= 0:
        summary.pop('physics', None)
    top5_not_valid = [g['not_valid'] for c in cases for g in c['grasps'][:5]]
    physics_s = [g['physics_s'] for c in cases for g in c['grasps'] if g.get('physics_s')]
    figures = {'cases': len(cases), 'scored_cases': len(scored),
               'executed_candidates': len(tasks), 'tries_per_candidate': args.tries,
               'objects': args.object_list, 'hands': args.hand_list, 'variant': args.variant,
               'model': args.model or 'shipped default', 'summary': summary,
               'top5_valid_share': 1.0 - float(np.mean(top5_not_valid)) if top5_not_valid
               else float('nan'),
               'rank_s_per_candidate': float(np.mean([c['rank_s_per_candidate'] for c in cases])),
               'physics_s_per_candidate': float(np.mean(physics_s)) if physics_s else None,
               'elapsed_s': time.perf_counter() - start, 'cases_detail': cases}
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, 'ranking.json'), 'w') as f:
        json.dump(figures, f, indent=1, default=float)
    if scored:
        _plot(summary, os.path.join(args.out, 'ranking.png'))
    text = _markdown(figures, per_case, cases)
    with open(os.path.join(args.out, 'ranking.md'), 'w') as f:
        f.write(text)
    if getattr(args, 'json', False):
        print(json.dumps({k: v for k, v in figures.items() if k != 'cases_detail'},
                         default=float))
    else:
        print(text)
    return 0


def _markdown(figures, per_case, cases):
    lines = ['# Ranking quality (`graspq bench ranking`)', '',
             f"{figures['scored_cases']} cases (objects {', '.join(figures['objects'])}; hands "
             f"{', '.join(figures['hands'])}; variant {figures['variant']}), "
             f"{figures['executed_candidates']} reachable candidates executed "
             f"{figures['tries_per_candidate']} times each; model: {figures['model']}; "
             f"{figures['elapsed_s']:.0f} s.", '',
             '| ordering | top-1 | top-5 |', '| --- | --- | --- |']
    for name, v in figures['summary'].items():
        lines.append(f"| {name} | {v['top1']:.3f} | {v['top5']:.3f} |")
    physics = figures['physics_s_per_candidate']
    lines += ['', f"Valid tries among the top 5: {figures['top5_valid_share']:.3f}. Compute per "
              f"candidate: ranking {1000 * figures['rank_s_per_candidate']:.0f} ms (generate, "
              f"close, reach, predict)"
              + (f", physics metric {physics:.1f} s "
                 f"({physics / figures['rank_s_per_candidate']:.0f}x)"
                 if physics else '') + '.', '',
              '| object | hand | pose | reachable / candidates | model top-1 | ceiling |',
              '| --- | --- | --- | --- | --- | --- |']
    for case, s in zip(cases, per_case):
        if s:
            lines.append(f"| {case['object']} | {case['hand']} | {case['orientation']} | "
                         f"{case['n_reachable']} / {case['n_candidates']} | "
                         f"{s['model'][0]:.2f} | {s['ceiling'][0]:.2f} |")
        else:
            lines.append(f"| {case['object']} | {case['hand']} | {case['orientation']} | "
                         f"0 / {case['n_candidates']} | - | - |")
    return '\n'.join(lines) + '\n'
