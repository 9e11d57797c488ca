"""``graspq execute``: run the ten-step lift protocol on selected candidates."""

import json
import sys

from graspq_core.cli.object_options import add_object_arguments, add_sampler_argument, object_spec
from graspq_core.engine import add_engine_arguments, engine_choice, summary_line
from graspq_core.errors import InputError
from graspq_core.cli.ranges import COUNT, SEED


def _execute(args):
    from graspq_core.execution.campaign import CampaignSpec, run_campaign
    from graspq_core.execution.clusters import StopRule
    if args.top is not None and args.top < 1:
        raise InputError(f'--top must be at least 1, got {args.top}')
    spec = object_spec(args)
    variants = tuple(v.strip() for v in args.weights.split(',') if v.strip())
    for v in variants:
        if v not in ('light', 'heavy'):
            raise InputError(f'--weights takes light and/or heavy, got {v!r}')
    try:
        overrides = json.loads(args.set) if args.set else None
        ids = None if args.orientation_ids is None else tuple(
            int(v) for v in args.orientation_ids.split(',') if v.strip())
    except ValueError as exc:
        raise InputError(f'bad --set JSON or --orientation-ids list: {exc}') from None
    if overrides is not None and not isinstance(overrides, dict):
        raise InputError('--set takes a JSON object, e.g. {"friction": {"hand_object": 0.8}}')
    campaign = CampaignSpec(object_spec=spec, hand=args.hand, top=args.top or 5,
                            candidates_path=args.candidates, generate=args.generate,
                            sampler=args.sampler,
                            selection=args.select, model=args.model,
                            orientations=args.orientations,
                            orientation_ids=ids,
                            variants=variants, rule=StopRule.parse(args.tries), seed=args.seed,
                            bag=args.bag, out_dir=args.out, jobs=args.jobs,
                            engine=engine_choice(args),
                            config_path=args.config, config=overrides,
                            record_stream=not args.no_stream)
    summary = run_campaign(campaign, progress=not args.json or sys.stderr.isatty())
    if args.json:
        print(json.dumps(summary, default=float))
    else:
        s = summary['scores']
        print(f'{summary["tries"]} tries on {summary["candidates"]} candidates '
              f'({summary["clusters"]} clusters, {summary["clusters_skipped"]} already done): '
              f'{s["SUCCESS"]} success, {s["FAIL"]} fail, {s["UNKNOWN"]} not valid '
              f'({100 * summary["not_valid_share"]:.0f} %); clusters {summary["cluster_labels"]}; '
              f'{summary["elapsed_s"]:.1f} s ({summary["execution_s"]:.1f} s executing, '
              f'{summary["sim_per_wall"]:.1f} simulated s per s)')
        if summary['dropped']:
            print('not executed: ' + ', '.join(f'{k} {v}' for k, v in summary['dropped'].items()))
        if not summary['tries'] and not summary['clusters_skipped']:
            print('nothing was executed: no candidate passed the closure and step 3 '
                  '(see "not executed")')
        print(f'table: {summary["table"]}' + (f'  bag: {summary["bag"]}' if summary['bag'] else ''))
        print(summary_line(summary['engine'], 'tries'))
    return 0


def register(subparsers):
    p = subparsers.add_parser(
        'execute', help='execute candidates with the ten-step lift protocol in simulation',
        description='Pick candidates (generated, or from a candidates.csv), run 3-5 tries per '
                    'candidate, orientation and weight with the thesis protocol, and write the '
                    'tries to tries.csv and a rosbag2 bag.')
    add_object_arguments(p)
    add_sampler_argument(p)
    p.add_argument('--hand', required=True, help='hand name or folder')
    p.add_argument('--top', type=COUNT, help='candidates to execute (default 5)')
    p.add_argument('--candidates', metavar='TABLE',
                   help='a candidates.csv (graspq generate) to pick from, instead of generating')
    p.add_argument('--generate', type=COUNT, default=200,
                   help='candidates to generate when no table is given (default 200)')
    p.add_argument('--select', choices=('random', 'best', 'stratified', 'predicted'),
                   default='best', help='how candidates are picked (default best; predicted: '
                                        'by the ranking model, as graspq rank orders them)')
    p.add_argument('--model', help='model directory for --select predicted (default: shipped)')
    p.add_argument('--orientations', type=COUNT, default=1,
                   help='most probable stable poses (gravity vectors) to try (default 1)')
    p.add_argument('--orientation-ids', metavar='I,J',
                   help='exactly these stable poses (indices, most probable first) instead')
    p.add_argument('--weights', default='light', help='object variants, e.g. light,heavy')
    p.add_argument('--tries', default='3-5', help='valid tries per cluster, MIN-MAX (default 3-5)')
    p.add_argument('--seed', type=SEED, default=0)
    p.add_argument('--bag', help='bag folder (created, or appended to when resuming)')
    p.add_argument('--out', help='folder of tries.csv (default: the bag\'s parent)')
    p.add_argument('--config', help='YAML file overriding simulation/config.yaml')
    p.add_argument('--set', help='JSON overrides of the execution settings')
    p.add_argument('--no-stream', action='store_true',
                   help='do not record pose / joint time series in the bag')
    add_engine_arguments(p)
    p.add_argument('--json', action='store_true', help='print a JSON summary')
    p.set_defaults(func=_execute)
