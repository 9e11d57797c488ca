"""``graspq relabel BAG --out BAG2``: recompute, re-cluster, relabel and re-predict recorded
tries."""

import json
from graspq_core.cli.ranges import CONE_EDGES, FRICTION


def _run(args):
    from graspq_core.relabel import relabel_bag
    summary = relabel_bag(args.bag, args.out, model=args.model, friction=args.friction,
                          cone_edges=args.cone_edges, table=args.table, progress=not args.json)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(f"relabelled {summary['tries']} tries into {summary['bag']}")
        print(f"  table: {summary['table']}")
        print(f"  cluster labels before {summary['cluster_labels_before']} "
              f"after {summary['cluster_labels_after']}")
        print(f"  force closure changed on {summary['force_closure_changed']} tries")
        if summary['predicted']:
            print(f"  predicted classes {summary['predicted']}")
    return 0


def register(subparsers):
    parser = subparsers.add_parser(
        'relabel', help='recompute metrics and labels of a recorded bag into a new bag',
        description='Recompute the ten metrics of every recorded try from its recorded contacts '
                    'with new parameters, re-cluster, relabel Robust / Fragile / Futile, '
                    're-predict with MODEL, and write a new bag and try table. The input bag is '
                    'not modified.')
    parser.add_argument('bag', help='input bag (folder or .mcap)')
    parser.add_argument('--out', required=True, help='output bag folder (must not exist)')
    parser.add_argument('--model', help='model directory for new predictions')
    parser.add_argument('--friction', type=FRICTION, default=0.4,
                        help='Coulomb friction, in (0, 10]')
    parser.add_argument('--cone-edges', type=CONE_EDGES, default=8,
                        help='friction cone edges, 3 to 32')
    parser.add_argument('--table', help='try table to write (default: OUT_tries.csv)')
    parser.add_argument('--json', action='store_true', help='print a JSON summary')
    parser.set_defaults(func=_run)
