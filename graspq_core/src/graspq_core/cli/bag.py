"""``graspq bag``: inspect and export graspq rosbag2 bags."""

import json
import sys


def _info(args):
    from graspq_core.bags import bag_info

    info = bag_info(args.bag)
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    print(f'Files:             {", ".join(info["files"])}')
    print(f'Bag size:          {info["size_bytes"] / 1024:.1f} KiB')
    print(f'Storage id:        {info["storage_identifier"]} (version {info["version"]}, '
          f'{info["ros_distro"]})')
    print(f'Duration:          {info["duration_s"]:.3f} s')
    print(f'Start:             {info["start_ns"] / 1e9:.3f} s')
    print(f'End:               {info["end_ns"] / 1e9:.3f} s')
    print(f'Messages:          {info["message_count"]}')
    print(f'Tries:             {info["tries"]}')
    print('Topic information:')
    for name, t in info['topics'].items():
        print(f'  Topic: {name} | Type: {t["type"]} | Count: {t["count"]} | '
              f'Serialization Format: {t["serialization_format"]}')
    return 0


def _export(args):
    from graspq_core.bags import read_tries
    from graspq_core.datasets_io import try_row, write_tries_csv
    from graspq_core.labels import record_labels

    tries = read_tries(args.bag)
    clusters, groups = record_labels(tries, 'cluster_id'), record_labels(tries, 'group_id')
    rows = [try_row(r, cluster_label=clusters[r.cluster_id], group_label=groups[r.group_id])
            for r in tries]
    write_tries_csv(rows, args.out)
    print(f'{len(tries)} tries -> {args.out}', file=sys.stderr)
    return 0


def register(subparsers):
    parser = subparsers.add_parser('bag', help='inspect and export graspq bags')
    sub = parser.add_subparsers(dest='bag_command', metavar='BAG_COMMAND', required=True)
    info = sub.add_parser('info', help='summary like `ros2 bag info`')
    info.add_argument('bag', help='bag folder (or .mcap file)')
    info.add_argument('--json', action='store_true', help='print the summary as JSON')
    info.set_defaults(func=_info)
    export = sub.add_parser('export', help='write the try table (tries.csv) of a bag: labels from '
                                           "the bag's tries, cand_* columns empty (a bag has no "
                                           'candidate metrics)')
    export.add_argument('bag', help='bag folder (or .mcap file)')
    export.add_argument('--out', required=True, help='CSV file to write')
    export.set_defaults(func=_export)
