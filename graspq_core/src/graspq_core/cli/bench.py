"""``graspq bench NAME``: benchmarks (speed and memory targets live there, not in unit tests).

The benchmarks are the ``graspq_bench`` package of the source checkout (``bench/``), installed
next to graspq_core by ``tools/setup.sh``; they are not part of the library.
"""

import argparse
import importlib

from graspq_core.errors import InputError
from graspq_core.cli.ranges import SECONDS, OneLineParser


def _benches():
    try:
        from graspq_bench import BENCHES
    except ImportError:
        return None
    return BENCHES


def _run(args):
    benches = _benches()
    if benches is None:
        raise InputError('the benchmarks come with the source checkout: '
                         'pip install -e bench (tools/setup.sh does)')
    if args.bench not in benches:
        raise InputError(f'unknown benchmark {args.bench!r} (known: {", ".join(benches)})')
    module = importlib.import_module(f'graspq_bench.{benches[args.bench]}')
    parser = OneLineParser(prog=f'graspq bench {args.bench}')
    parser.add_argument('--json', action='store_true', default=args.json)
    parser.add_argument('--seconds', type=SECONDS, default=args.seconds)
    if hasattr(module, 'add_arguments'):
        module.add_arguments(parser)
    extra = parser.parse_args(args.options)
    for key, value in vars(extra).items():
        setattr(args, key, value)
    status = module.run(args)
    scope = getattr(module, 'SCOPE', None)
    if scope and not args.json:   # what the figures include and leave out (JSON: results.md)
        print(f'includes: {scope["includes"]}; leaves out: {scope["leaves_out"]}')
    return status


def register(subparsers):
    benches = _benches() or {}
    parser = subparsers.add_parser(
        'bench', help='run a benchmark and print its figures',
        description='Benchmarks: ' + (', '.join(benches) or 'none installed (pip install -e bench)')
        + '. Options after NAME go to that benchmark.')
    parser.add_argument('bench', metavar='NAME', help='which benchmark')
    parser.add_argument('--json', action='store_true', help='print the figures as JSON')
    parser.add_argument('--seconds', type=SECONDS, default=None,
                        help='time budget per measured stage (default: the bench decides)')
    parser.add_argument('options', nargs=argparse.REMAINDER,
                        help="the benchmark's own options")
    parser.set_defaults(func=_run)
