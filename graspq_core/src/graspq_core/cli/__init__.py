"""The ``graspq`` command: one module per subcommand group, thin over the library.

Each module in :data:`COMMAND_MODULES` has ``register(subparsers)``, which adds its parser(s) and
sets ``func`` (called with the parsed namespace, returning an exit status).
"""

import importlib
import sys

from graspq_core import __version__
from graspq_core.cli.ranges import OneLineParser
from graspq_core.errors import GraspqError

COMMAND_MODULES = (
    'graspq_core.cli.run',
    'graspq_core.cli.bench',
    'graspq_core.cli.learning',
    'graspq_core.cli.metrics',
    'graspq_core.cli.analyze',
    'graspq_core.cli.objects',
    'graspq_core.cli.hands',
    'graspq_core.cli.generate',
    'graspq_core.cli.bag',
    'graspq_core.cli.execute',
    'graspq_core.cli.campaign',
    'graspq_core.cli.relabel',
    'graspq_core.cli.rank',
    'graspq_core.cli.tables',
    'graspq_core.cli.up',
)


def build_parser():
    """Build the argument parser with every subcommand registered."""
    parser = OneLineParser(
        prog='graspq',
        description='graspq: which grasps will hold. Candidates, quality metrics, simulated '
                    'execution, success prediction and hand evaluation.')
    parser.add_argument('--version', action='version', version=f'graspq {__version__}')
    subparsers = parser.add_subparsers(dest='command', metavar='COMMAND')
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(subparsers)
    return parser


def main(argv=None):
    """Entry point of the ``graspq`` console script; returns the exit status."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:   # --help (0) or a bad argument (2, one line already printed)
        return exc.code if isinstance(exc.code, int) else 2
    if not getattr(args, 'func', None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except GraspqError as exc:
        print(f'graspq {args.command}: error: {exc}', file=sys.stderr)
        return 2
    except OSError as exc:
        # a path the user gave that cannot be read or written (a folder under a file, no
        # permission, a full disk): one line, like any other bad input
        where = f' {exc.filename}' if exc.filename else ''
        print(f'graspq {args.command}: error: cannot use{where}: {exc.strerror or exc}',
              file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f'graspq {args.command}: interrupted', file=sys.stderr)
        return 130


if __name__ == '__main__':
    sys.exit(main())
