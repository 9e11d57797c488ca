"""``graspq hands list | constants | benchmark | sweep``: hand models, their constants, the hand
benchmark (thesis 6.2, 6.4) and design sweeps (thesis 6.5)."""

import json

from graspq_core.cli import object_options
from graspq_core.engine import add_engine_arguments, engine_choice
from graspq_core.cli.ranges import COUNT, SEED, integer


def list_hands():
    from graspq_core.hands import list_hands as names   # when a subcommand runs: numpy, yaml
    return names()


def load_hand(name):
    from graspq_core.hands import load_hand as load
    return load(name)


def _list(args):
    rows = []
    for name in list_hands():
        hand = load_hand(name)
        rows.append({'name': name, 'title': hand.description.get('title', name),
                     'joints': len(hand.joint_names),
                     'closing_rule': hand.description['closing']['rule'],
                     'preshapes': len(hand.preshapes), 'palm_offset': hand.palm_offset,
                     'area_max': hand.area_max, 'volume_max': hand.volume_max,
                     'urdf': str(hand.urdf_path)})
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        print(f'{"name":<14} {"joints":>6} {"rule":<12} {"preshapes":>9} {"area_max":>10} '
              f'{"volume_max":>11}  title')
        for r in rows:
            area = '-' if r['area_max'] is None else f'{r["area_max"]:.4g}'
            vol = '-' if r['volume_max'] is None else f'{r["volume_max"]:.4g}'
            print(f'{r["name"]:<14} {r["joints"]:>6} {r["closing_rule"]:<12} {r["preshapes"]:>9} '
                  f'{area:>10} {vol:>11}  {r["title"]}')
    return 0


def _constants(args):
    from graspq_core.hands.constants import area_max, volume_max, write_constants
    hand = load_hand(args.hand)
    area = area_max(hand)
    volume, stats = volume_max(hand, n_objects=args.objects, per_object=args.per_object,
                               seed=args.seed, progress=True)
    out = {'hand': hand.name, 'area_max': area, 'volume_max': volume, 'monte_carlo': stats}
    if args.write:
        out['written'] = str(write_constants(hand, {'area_max': area, 'volume_max': volume}))
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        print(f'{hand.name}: area_max {area:.6g} m^2, volume_max {volume:.6g} '
              f'({stats["closures"]} closures, {stats["with_hull"]} with a hull; '
              f'p50 {stats["p50"]:.3g}, p90 {stats["p90"]:.3g})'
              + (f'; written to {out["written"]}' if args.write else ''))
    return 0


def _names(text, what):
    names = [t.strip() for t in str(text).split(',') if t.strip()]
    if not names:
        from graspq_core.errors import InputError
        raise InputError(f'--{what} needs a comma-separated list')
    return names


def _object_specs(args):
    return object_options.specs_of_names(args, _names(args.objects, 'objects'))


def _print(args, summary, lines):
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print('\n'.join(lines))


def _benchmark(args):
    from graspq_core.analysis.hand_benchmark import (benchmark_hands, timing_note,
                                                     write_benchmark_report)
    result = benchmark_hands(_names(args.hands, 'hands'), _object_specs(args),
                             args.out, candidates=args.candidates, seed=args.seed,
                             jobs=args.jobs, model=args.model,
                             sensitivity_references=args.sensitivity_references,
                             sensitivity_variations=args.sensitivity_variations,
                             engine=engine_choice(args))
    summary = write_benchmark_report(result, args.out)
    summary['timing'] = timing_note(result)
    lines = [f'{"hand":<28} {"grasps":>7} {"fc":>5} {"robust":>7} {"fragile":>8} {"futile":>7}']
    for hand, row in result.summary.iterrows():
        lines.append(f'{hand:<28} {int(row["with_contact"]):>7} {int(row["force_closure"]):>5} '
                     f'{row["robust"]:>7.2f} {row["fragile"]:>8.2f} {row["futile"]:>7.2f}')
    lines += [f'timing: {summary["timing"]}', f'report: {summary["report"]}']
    _print(args, summary, lines)
    return 0


def _sweep(args):
    from graspq_core.analysis.sweep import run_sweep, write_sweep_report
    from graspq_core.hands.variants import parse_range
    grid = [parse_range(p) for p in args.param]
    designs, result, best = run_sweep(args.hand, grid, _object_specs(args), args.out,
                                      candidates=args.candidates, seed=args.seed, jobs=args.jobs,
                                      model=args.model,
                                      sensitivity_references=args.sensitivity_references,
                                      sensitivity_variations=args.sensitivity_variations,
                                      engine=engine_choice(args))
    summary = write_sweep_report(designs, result, best, grid, args.out, load_hand(args.hand).name)
    lines = [f'{len(designs)} designs; best {best} (robust {designs.loc[best, "robust"]:.3f}, '
             f'{int(designs.loc[best, "with_contact"])} grasps)', f'report: {summary["report"]}']
    _print(args, summary, lines)
    return 0


def _evaluation_options(p, sensitivity_default):
    object_options.add_object_arguments(p, many=True)
    p.add_argument('--out', required=True, help='output folder (tables, report.md, PNGs, CSVs)')
    p.add_argument('--candidates', type=COUNT, default=100,
                   help='candidates per hand and object (default 100; thesis 1000)')
    p.add_argument('--model', default=None,
                   help='success model directory (default: the shipped model)')
    add_engine_arguments(p)
    p.add_argument('--seed', type=SEED, default=0)
    p.add_argument('--sensitivity-references', type=integer(0), default=sensitivity_default,
                   help=f'references per hand and object for GSI_N (default '
                        f'{sensitivity_default}; thesis 20; 0 skips)')
    p.add_argument('--sensitivity-variations', type=COUNT, default=20,
                   help='pose variations per reference (default 20; thesis 50)')
    p.add_argument('--json', action='store_true', help='print one JSON summary on stdout')


def register(subparsers):
    parser = subparsers.add_parser('hands', help='hand models: list them, compute their constants')
    sub = parser.add_subparsers(dest='hands_command', metavar='ACTION', required=True)
    p = sub.add_parser('list', help='list the built-in hands')
    p.add_argument('--json', action='store_true', help='print JSON')
    p.set_defaults(func=_list)
    p = sub.add_parser('constants',
                       help='recompute area_max and volume_max (Monte Carlo) of a hand')
    p.add_argument('hand', help='hand name or folder')
    p.add_argument('--objects', type=COUNT, default=12,
                   help='random primitive objects (default 12)')
    p.add_argument('--per-object', type=COUNT, default=40,
                   help='random candidates closed per object (default 40)')
    p.add_argument('--seed', type=SEED, default=0)
    p.add_argument('--write', action='store_true', help="store the values in the hand's hand.yaml")
    p.add_argument('--json', action='store_true', help='print JSON')
    p.set_defaults(func=_constants)
    p = sub.add_parser('benchmark', help='compare hands: metric statistics, GSI_N, feasibility, '
                                         'predicted Robust/Fragile/Futile shares (thesis 6.2, 6.4)')
    p.add_argument('--hands', required=True, help='comma-separated hand names or folders')
    _evaluation_options(p, 2)
    p.set_defaults(func=_benchmark)
    p = sub.add_parser('sweep', help='design sweep over hand parameters (thesis 6.5)')
    p.add_argument('--hand', required=True, help='base hand (its hand.yaml declares parameters)')
    p.add_argument('--param', action='append', required=True, metavar='NAME=START:STOP:STEP',
                   help='a design parameter and its values (STOP included; or NAME=V1,V2); '
                        'repeat for a grid')
    _evaluation_options(p, 0)
    p.set_defaults(func=_sweep)
