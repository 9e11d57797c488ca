"""``graspq tables build``: precompute the grasp tables of objects and hands on all cores."""

import json
import time

from graspq_core.cli import object_options
from graspq_core.engine import add_engine_arguments, engine_choice
from graspq_core.errors import InputError
from graspq_core.cli.ranges import COUNT, SEED, integer


def _build(args):
    from graspq_core import grasp_tables
    from graspq_core.hands import load_hand
    from graspq_core.ranking import GraspPipeline
    if args.candidates < 1:
        raise InputError(f'--candidates must be at least 1, got {args.candidates}')
    if args.jobs is not None and args.jobs < 1:
        raise InputError(f'--jobs must be at least 1, got {args.jobs}')
    from graspq_core.candidates import CandidateParams
    pipeline = GraspPipeline(CandidateParams(sampler=args.sampler))
    rows = []
    for object_id in args.object:
        obj = object_options.load(args, object_id)
        pipeline.register_object(obj.id, obj)
        for hand_name in args.hand:
            hand = load_hand(hand_name)
            # one table per resting pose: the ranking generates only approaches from above it
            for o in tuple(args.orientation or (0,)):
                start = time.perf_counter()
                params = pipeline.params_for(obj.id, args.candidates, o)
                row = grasp_tables.build(obj, hand, params, args.seed, args.jobs,
                                         engine=engine_choice(args), orientation_ids=(o,))
                row['orientation_id'] = o
                row['seconds'] = round(time.perf_counter() - start, 3)
                rows.append(row)
                if not args.json:
                    print(f'{row["object"]} x {row["hand"]}, resting pose {o}: '
                          f'{row["candidates"]} candidates, {row["closed"]} closed now, '
                          f'{row["statuses"]}, {row["seconds"]:.1f} s -> {row["path"]}')
    grasp_tables.shutdown()
    if args.json:
        print(json.dumps({'tables': rows}))
    return 0


def register(subparsers):
    p = subparsers.add_parser('tables', help='grasp tables: closures computed once per object, '
                                             'hand and generator settings')
    sub = p.add_subparsers(dest='tables_command', metavar='ACTION')
    b = sub.add_parser('build', help='close every candidate of the tables on all cores',
                       description='Generate the candidates of each object x hand and close '
                                   'them all (all cores), so that later RankGrasps calls with '
                                   'the same --candidates and --seed only filter and predict.')
    object_options.add_object_arguments(b, repeat=True)
    object_options.add_sampler_argument(b)
    b.add_argument('--hand', action='append', required=True, help='hand name (repeatable)')
    b.add_argument('--candidates', type=COUNT, default=200,
                   help='candidates per table (RankGrasps max_candidates; default 200)')
    b.add_argument('--seed', type=SEED, default=0)
    b.add_argument('--orientation', type=integer(0), action='append',
                   help='resting pose index to close in (repeatable; default 0, most probable)')
    add_engine_arguments(b)
    b.add_argument('--json', action='store_true')
    b.set_defaults(func=_build)
    p.set_defaults(func=lambda args: p.print_help() or 2)
