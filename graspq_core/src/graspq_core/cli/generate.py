"""``graspq generate`` (candidates, closures and metrics into a table) and ``graspq render``."""

import json
import os

from graspq_core.cli.object_options import add_object_arguments, add_sampler_argument, object_spec
from graspq_core.engine import add_engine_arguments, engine_choice
from graspq_core.errors import InputError
from graspq_core.cli.ranges import COUNT, SEED


def _params(args):
    from graspq_core.candidates import CandidateParams
    return CandidateParams(sampler=args.sampler, max_candidates=args.max, method=args.method)


def _generate(args):
    from graspq_core.candidate_table import generate_table
    if args.max is not None and args.max < 1:
        raise InputError(f'--max must be at least 1, got {args.max}')
    if args.jobs is not None and args.jobs < 1:
        raise InputError(f'--jobs must be at least 1, got {args.jobs}')
    out = args.out or os.path.join('graspq_out', f'{args.object}_{args.hand}'.replace(os.sep, '_'))
    if os.path.exists(out) and not os.path.isdir(out):
        raise InputError(f'--out {out} is a file, not a folder')
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as exc:
        raise InputError(f'--out {out}: cannot make the folder ({exc.strerror})') from None
    summary = generate_table(object_spec(args), args.hand, out, seed=args.seed, jobs=args.jobs,
                             params=_params(args), engine=engine_choice(args))
    if args.json:
        print(json.dumps(summary))
    else:
        print(f'{summary["path"]}: {summary["generated"]} candidates ({summary["skipped"]} already '
              f'there), {summary["in_collision"]} in collision, {summary["with_contact"]} with '
              f'contact, {summary["no_contact"]} without, {summary["force_closure"]} in force '
              f'closure; {summary["elapsed_s"]:.1f} s')
    return 0


def _render(args):
    from graspq_core.candidate_registry import lookup
    from graspq_core.candidates import generate_candidates, resting_on
    from graspq_core.closure import close_candidate
    from graspq_core.hands import load_hand
    from graspq_core.objects import load_object
    from graspq_core.render import render_grasp
    obj = load_object(**object_spec(args))
    hand = load_hand(args.hand)
    if lookup(args.candidate) is not None:   # handed out by a ranking: rebuilt as it was
        return _render_handed_out(args, obj, hand)
    # the candidates graspq generate closes: for the table sampler, those of resting pose 0
    params = resting_on(_params(args), obj, 0) if args.sampler == 'table' else _params(args)
    cands = {c.id: c for c in generate_candidates(obj, hand, params, seed=args.seed)}
    if args.candidate not in cands:
        raise InputError(f'no candidate {args.candidate!r} for {obj.id} x {hand.name} with seed '
                         f'{args.seed} and --max {args.max} (see the table of graspq generate)')
    from graspq_core.closure import closure_world
    with closure_world(obj, hand) as world:   # the picture is taken in the closure's world
        result = close_candidate(obj, hand, cands[args.candidate], world=world)
        render_grasp(result, obj, args.out, size=(args.width, args.height), yaw=args.yaw,
                     pitch=args.pitch, world_from_object=world.object_pose())
    info = {'out': args.out, 'candidate_id': args.candidate, 'status': result.status,
            'n_contacts': len(result.grasp.contacts) if result.grasp else 0}
    print(json.dumps(info) if args.json else
          f'{args.out}: {args.candidate} {result.status}, {info["n_contacts"]} contacts')
    return 0


def _render_handed_out(args, obj, hand):
    from graspq_core.render import render_grasp
    from graspq_core.render_ranking import entry_for, rebuild_closure
    item = entry_for(args.candidate, args.object, args.hand)
    with rebuild_closure(item, obj, hand) as (_, result, offset, placed):
        render_grasp(result, obj, args.out, size=(args.width, args.height), yaw=args.yaw,
                     pitch=args.pitch, world_from_object=placed)
    info = {'out': args.out, 'candidate_id': args.candidate, 'status': result.status,
            'n_contacts': len(result.grasp.contacts) if result.grasp else 0,
            'source': 'ranking', 'orientation_id': item['orientation_id'],
            'closed_from_offset_m': offset}
    same = '' if offset is None else (
        ', closed from the ranking\'s pose' if offset <= 1e-3 else
        f', closed {offset * 1e3:.1f} mm from the ranking\'s pose')
    print(json.dumps(info) if args.json else
          f'{args.out}: {args.candidate} {result.status}, {info["n_contacts"]} contacts '
          f'(as ranked, resting pose {item["orientation_id"]}{same})')
    return 0


def _common(p):
    add_object_arguments(p, variant=True)
    add_sampler_argument(p)
    p.add_argument('--hand', required=True, help='hand name (graspq hands list) or folder')
    p.add_argument('--max', type=COUNT, default=1000, help='candidate cap (default 1000)')
    p.add_argument('--seed', type=SEED, default=0)
    p.add_argument('--method', choices=('rays', 'random'), default='rays',
                   help='the thesis sampler: approach rays or random surface points')
    p.add_argument('--json', action='store_true', help='print one JSON summary on stdout')


def register(subparsers):
    p = subparsers.add_parser('generate', help='candidates, closures and metrics into a table')
    _common(p)
    p.add_argument('--out', default=None, help='output folder (candidates.csv is written there)')
    add_engine_arguments(p)
    p.set_defaults(func=_generate)
    p = subparsers.add_parser('render', help='picture of one closed candidate (headless)')
    _common(p)
    p.add_argument('--candidate', required=True,
                   help='candidate id: one a ranking handed out here (graspq rank, RankGrasps, '
                        'the demo; rebuilt as ranked), else one of the generated table')
    p.add_argument('--out', required=True, help='PNG file')
    p.add_argument('--width', type=COUNT, default=640)
    p.add_argument('--height', type=COUNT, default=480)
    p.add_argument('--yaw', type=float, default=None,
                   help='camera yaw, degrees (default: across the approach axis)')
    p.add_argument('--pitch', type=float, default=None, help='camera pitch, degrees (default -25)')
    p.set_defaults(func=_render)
