"""``graspq hands list | constants HAND``: the hand models and their per-hand metric constants."""

import json

from graspq_core.hands import list_hands, load_hand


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


def register(subparsers):
    parser = subparsers.add_parser('hands', help='hand models: list them, compute their constants')
    sub = parser.add_subparsers(dest='hands_command', metavar='ACTION', required=True)
    p = sub.add_parser('list', help='list the built-in hands')
    p.add_argument('--json', action='store_true', help='print JSON')
    p.set_defaults(func=_list)
    p = sub.add_parser('constants', help='recompute area_max and volume_max (Monte Carlo) of a hand')
    p.add_argument('hand', help='hand name or folder')
    p.add_argument('--objects', type=int, default=12, help='random primitive objects (default 12)')
    p.add_argument('--per-object', type=int, default=40,
                   help='random candidates closed per object (default 40)')
    p.add_argument('--seed', type=int, default=0)
    p.add_argument('--write', action='store_true', help="store the values in the hand's hand.yaml")
    p.add_argument('--json', action='store_true', help='print JSON')
    p.set_defaults(func=_constants)
