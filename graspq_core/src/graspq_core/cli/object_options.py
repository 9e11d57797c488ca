"""The object options of every command that takes an object: ``--object`` (or ``--objects``),
``--mass`` and ``--density``, read one way.

A built-in object needs neither (its light / heavy variants carry masses); a user mesh (OBJ, STL,
PLY path) needs one of them, and either overrides a built-in's variant. The values are checked
here, before any work, so a bad one gets one line and exit status 2 from every command alike.
"""

import math

from graspq_core.errors import InputError


def add_object_arguments(parser, many=False, required=True, variant=False, repeat=False):
    """Add ``--object`` (``--objects`` when ``many``: comma-separated; repeatable ``--object``
    when ``repeat``), ``--mass`` and ``--density`` (and ``--variant`` when ``variant``) to an
    argparse parser."""
    if repeat:
        parser.add_argument('--object', action='append', required=required,
                            help='built-in object id or mesh path (OBJ, STL, PLY; repeatable)')
    elif many:
        parser.add_argument('--objects', required=required,
                            help="comma-separated built-in ids or mesh paths (OBJ, STL, PLY)")
    else:
        parser.add_argument('--object', required=required,
                            help='built-in object id or mesh path (OBJ, STL, PLY)')
    parser.add_argument('--mass', type=float, default=None,
                        help='object mass, kg: needed by a mesh path (or --density); '
                             "overrides a built-in's variant")
    parser.add_argument('--density', type=float, default=None,
                        help='object density, kg/m^3: alternative to --mass')
    if variant:
        parser.add_argument('--variant', choices=('light', 'heavy'), default=None,
                            help="a built-in's weight (default light)")


def add_sampler_argument(parser):
    """Add ``--sampler table|thesis`` (default table) to an argparse parser."""
    from graspq_core.candidates import SAMPLERS
    parser.add_argument('--sampler', choices=SAMPLERS, default='table',
                        help='candidate sampler: table (an object resting on the table; '
                             "default) or thesis (the thesis's approach rays, for its analyses)")


def mass_options(args):
    """dict of the given ``mass`` / ``density`` (kg, kg/m^3), checked: finite, positive, not
    both."""
    given = {}
    for key, unit in (('mass', 'kg'), ('density', 'kg/m^3')):
        value = getattr(args, key, None)
        if value is None:
            continue
        if not (math.isfinite(value) and value > 0):
            raise InputError(f'--{key} must be a positive number of {unit}, got {value}')
        given[key] = float(value)
    if len(given) == 2:
        raise InputError('give --mass or --density, not both')
    return given


def object_spec(args, name=None):
    """The :func:`graspq_core.objects.load_object` keyword arguments of the command's object
    (``name`` when given, else ``--object``), with ``--mass`` / ``--density`` / ``--variant``."""
    spec = {'name': name if name is not None else args.object, **mass_options(args)}
    variant = getattr(args, 'variant', None)
    if variant is not None:
        if 'mass' in spec or 'density' in spec:
            raise InputError('give --variant or --mass / --density, not both')
        spec['variant'] = variant
    return spec


def load(args, name=None):
    """The ObjectModel of the command's object (see :func:`object_spec`)."""
    from graspq_core.objects import load_object
    return load_object(**object_spec(args, name))


def specs_of_names(args, names):
    """load_object keyword arguments for each of ``names``: ``--mass`` / ``--density`` apply to
    the mesh paths (the built-ins keep their variants)."""
    from graspq_core.objects import BUILTINS
    given = mass_options(args)
    return [{'name': n, **({} if n in BUILTINS else given)} for n in names]


def object_names(args):
    """The names of ``--objects``: comma-separated, ``all`` for every built-in."""
    names = [v.strip() for v in (args.objects or '').split(',') if v.strip()]
    if names == ['all']:
        from graspq_core.objects import list_objects
        names = [o['id'] if isinstance(o, dict) else getattr(o, 'id', o) for o in list_objects()]
    if not names:
        raise InputError('--objects names no object')
    return names


def into_pipeline(pipeline, args, name=None):
    """Load the command's object and make it the pipeline's ``name`` (default ``--object``):
    the pipeline then never resolves the name itself (a mesh path has no mass of its own).
    Returns the ObjectModel."""
    name = name if name is not None else args.object
    obj = load(args, name)
    pipeline.register_object(name, obj)
    return obj
