"""``graspq objects list|show``: the object library."""

import json

from graspq_core.cli import object_options
from graspq_core.constants import VARIANTS
from graspq_core.cli.ranges import real


def _catalogue():
    """The built-in objects' rows (graspq_core.objects.library.catalogue): the shipped copy, read
    without building a mesh (trimesh and 48 meshes took 3 s); built when the file is missing."""
    from pathlib import Path
    path = Path(__file__).resolve().parent.parent / 'data' / 'objects.json'
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        from graspq_core.objects.library import catalogue
        return catalogue()


def _list(args):
    rows = _catalogue()
    if args.json:
        print(json.dumps(rows))
        return 0
    print(f'{"id":<10} {"size (cm)":<18} {"class":<7} {"light kg":>8} {"heavy kg":>8}  description')
    for row in rows:
        size = ' x '.join(f'{100 * x:.1f}' for x in row['extents'])
        print(f'{row["id"]:<10} {size:<18} {row["size_class"]:<7} {row["mass_light"]:>8.4f} '
              f'{row["mass_heavy"]:>8.4f}  {row["description"]}')
    return 0


def _show(args):
    import numpy as np

    from graspq_core.objects import load_object
    obj = load_object(args.object, variant=args.variant, scale=args.scale,
                      **object_options.mass_options(args))
    info = obj.summary()
    if args.json:
        print(json.dumps(info))
        return 0
    for key, value in info.items():
        if isinstance(value, float):
            value = f'{value:.6g}'
        elif isinstance(value, list) and value and isinstance(value[0], (list, float)):
            value = json.dumps(np.round(np.asarray(value, dtype=float), 6).tolist())
        print(f'{key:<15} {value}')
    return 0


def register(subparsers):
    parser = subparsers.add_parser('objects', help='list and inspect objects')
    sub = parser.add_subparsers(dest='objects_command', metavar='ACTION', required=True)
    p_list = sub.add_parser('list', help='the built-in objects with sizes and masses')
    p_list.add_argument('--json', action='store_true', help='print JSON only')
    p_list.set_defaults(func=_list)
    p_show = sub.add_parser('show', help='physical properties of one object')
    p_show.add_argument('object', help='built-in id or path to an OBJ/STL/PLY mesh')
    p_show.add_argument('--variant', choices=VARIANTS, default=None, help='built-in weight')
    p_show.add_argument('--mass', type=float, default=None,
                        help='mass, kg: needed by a mesh path (or --density)')
    p_show.add_argument('--density', type=float, default=None, help='density, kg/m^3')
    p_show.add_argument('--scale', type=real(0.0, low_open=True), default=1.0,
                        help='mesh units to metres (0.001 for mm)')
    p_show.add_argument('--json', action='store_true', help='print JSON only')
    p_show.set_defaults(func=_show)
