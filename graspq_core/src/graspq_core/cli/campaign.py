"""``graspq campaign``: executed tries over many objects and hands -> bags + one dataset."""

import json
import sys

from graspq_core.cli.object_options import (add_object_arguments, add_sampler_argument,
                                            mass_options, object_names)
from graspq_core.engine import add_engine_arguments, engine_choice
from graspq_core.errors import InputError
from graspq_core.cli.ranges import COUNT, SEED


def _split(text):
    return [v.strip() for v in (text or '').split(',') if v.strip()]


def _run(args):
    from graspq_core.execution.campaign_grid import run_campaigns
    from graspq_core.execution.clusters import StopRule
    objects = object_names(args)
    given = mass_options(args)
    variants = _split(args.weights)
    if set(variants) - {'light', 'heavy'} or not variants:
        raise InputError(f'--weights takes light and/or heavy, got {args.weights!r}')
    summary = run_campaigns(objects, _split(args.hands), args.out, per_object=args.per_object,
                            orientations=args.orientations, variants=variants,
                            generate=args.generate, selection=args.select,
                            rule=StopRule.parse(args.tries), seed=args.seed, jobs=args.jobs,
                            record_stream=args.stream, mass=given.get('mass'),
                            density=given.get('density'),
                            progress=not args.json or sys.stderr.isatty(),
                            engine=engine_choice(args), sampler=args.sampler)
    if args.json:
        print(json.dumps(summary, default=float))
    else:
        for run in summary['runs']:
            if not run['tries']:
                print(f"{run['object']} x {run['hand']}: nothing executed; not executed: "
                      + (', '.join(f'{k} {v}' for k, v in run['dropped'].items()) or 'none'))
        print(f"{summary['tries']} tries over {len(summary['objects'])} objects x "
              f"{len(summary['hands'])} hands: {summary['scores']}; "
              f"{summary['elapsed_s']:.0f} s; dataset {summary['table']}")
    return 0


def _enrich(args):
    from graspq_core.execution.campaign_grid import enrich_tries
    summary = enrich_tries(args.campaign)
    print(json.dumps(summary) if args.json else
          f"{summary['table']}: candidate features for {summary['filled']} of "
          f"{summary['tries']} tries")
    return 0


def register(subparsers):
    p = subparsers.add_parser(
        'campaign', help='executed tries over many objects and hands (bags + one dataset)',
        description='For every object and hand: generate candidates, close them, select some, '
                    'run the lift protocol 3-5 times per candidate, gravity vector and weight; '
                    'write a bag and try table per run and one merged OUT/tries.csv.')
    add_object_arguments(p, many=True)
    p.add_argument('--hands', required=True, help='comma-separated hand names')
    p.add_argument('--out', required=True, help='output folder')
    p.add_argument('--per-object', type=COUNT, default=8, help='candidates per object and hand')
    p.add_argument('--orientations', type=COUNT, default=2, help='gravity vectors per candidate')
    p.add_argument('--weights', default='light,heavy', help='object variants')
    p.add_argument('--generate', type=COUNT, default=200, help='candidates generated per run')
    add_sampler_argument(p)
    p.add_argument('--select', choices=('random', 'best', 'stratified'), default='stratified')
    p.add_argument('--tries', default='3-5', help='valid tries per cluster, MIN-MAX')
    p.add_argument('--seed', type=SEED, default=0)
    add_engine_arguments(p)
    p.add_argument('--stream', action='store_true',
                   help='record pose and joint streams in the bags (bigger bags)')
    p.add_argument('--json', action='store_true', help='print a JSON summary')
    p.set_defaults(func=_run)
    p = subparsers.add_parser(
        'campaign-features', help="fill a campaign's candidate feature columns from its runs",
        description="Recompute the cand_force_closure and closure-feature columns of a "
                    "campaign's tries.csv from its runs' candidate tables (campaigns run before "
                    "those columns were recorded).")
    p.add_argument('campaign', help='the campaign folder (graspq campaign --out)')
    p.add_argument('--json', action='store_true')
    p.set_defaults(func=_enrich)
    register_physics(subparsers)


def _physics(args):
    from graspq_core.execution.physics_metric import annotate
    objects = _split(args.objects) or None
    summary = annotate(args.data, n=args.n, objects=objects, seed=args.seed, jobs=args.jobs,
                       progress=not args.json or sys.stderr.isatty(), engine=engine_choice(args))
    print(json.dumps(summary) if args.json else
          f"physics metric for {summary['candidates']} candidates (N = {summary['n']}): "
          f"{summary['seconds_per_candidate']:.2f} s per candidate; wrote {summary['table']}")
    return 0


def register_physics(subparsers):
    p = subparsers.add_parser(
        'physics', help='physics-metric baseline: success rate of N perturbed simulations',
        description='Add physics_success_rate / physics_seconds to a campaign dataset: per '
                    'candidate, the success rate of N perturbed dynamic simulations of the lift '
                    'protocol (Kappler et al. 2015 style baseline).')
    p.add_argument('--data', required=True, help='campaign folder (with tries.csv and runs/)')
    p.add_argument('--n', type=COUNT, default=30, help='simulations per candidate (default 30)')
    p.add_argument('--objects', help='only these objects (e.g. the held-out test objects)')
    p.add_argument('--seed', type=SEED, default=0)
    add_engine_arguments(p)
    p.add_argument('--json', action='store_true')
    p.set_defaults(func=_physics)
