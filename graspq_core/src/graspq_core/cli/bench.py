"""``graspq bench NAME``: benchmarks (speed and memory targets live here, not in unit tests).

Each entry of :data:`BENCHES` maps a name to ``'module:function'``; the function takes the parsed
namespace and returns an exit status. Modules are imported only when their bench runs.
"""

import importlib

BENCHES = {
    'learning': 'graspq_core.learning.bench:run',
    'analysis': 'graspq_core.analysis.bench:run',
    'candidates': 'graspq_core.candidates:bench',
    'metrics': 'graspq_core.metrics.bench:run',
    'bags': 'graspq_core.bags.bench:run',
    'closure': 'graspq_core.closure_bench:run',
    'execute': 'graspq_core.execution.bench:run',
    'hands': 'graspq_core.analysis.hand_bench:run',
}


def _run(args):
    module_name, func_name = BENCHES[args.bench].split(':')
    return getattr(importlib.import_module(module_name), func_name)(args)


def register(subparsers):
    parser = subparsers.add_parser('bench', help='run a benchmark and print its figures')
    parser.add_argument('bench', choices=sorted(BENCHES) or ['none'], help='which benchmark')
    parser.add_argument('--json', action='store_true', help='print the figures as JSON')
    parser.add_argument('--seconds', type=float, default=None,
                        help='time budget per measured stage (default: the bench decides)')
    parser.set_defaults(func=_run)
