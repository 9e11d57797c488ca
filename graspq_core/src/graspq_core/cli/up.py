"""``graspq up``: start the whole node suite as separate processes; Ctrl-C stops it cleanly.

The stand-in for ``ros2 launch graspq_nodes graspq.launch.py`` on machines without launch. Each
node is started as ``<prefix>/lib/graspq_nodes/<node> --ros-args --params-file <file>``, resolved
through the ament index like ``graspq run``; on SIGINT / SIGTERM every node gets SIGINT and is
waited for (killed after ``--grace`` seconds).
"""

import os
import signal
import subprocess
import sys
import time

from graspq_core.cli.run import find_executable, package_prefix
from graspq_core.errors import InputError

SUITE = ('object_tracker', 'candidate_generator', 'metric_evaluator', 'success_predictor',
         'grasp_ranker', 'grasp_executor')


def default_params_file():
    return os.path.join(package_prefix('graspq_nodes'), 'share', 'graspq_nodes', 'config',
                        'graspq.yaml')


def start_suite(nodes=SUITE, params_file=None, log_dir=None, extra_args=()):
    """Start the nodes; returns a list of (name, Popen)."""
    params_file = params_file or default_params_file()
    if not os.path.isfile(params_file):
        raise InputError(f'parameter file {params_file} does not exist')
    procs = []
    for name in nodes:
        argv = [find_executable('graspq_nodes', name), '--ros-args', '--params-file', params_file,
                *extra_args]
        out = None
        if log_dir:
            os.makedirs(log_dir, exist_ok=True)
            out = open(os.path.join(log_dir, f'{name}.log'), 'ab')
        procs.append((name, subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT if out
                                             else None, start_new_session=True)))
    return procs


def stop_suite(procs, grace=10.0):
    """SIGINT every node, wait up to ``grace`` s, then SIGKILL the rest. Returns exit codes."""
    for _, p in procs:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGINT)
    end = time.monotonic() + grace
    codes = {}
    for name, p in procs:
        try:
            codes[name] = p.wait(max(0.1, end - time.monotonic()))
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            codes[name] = p.wait()
    return codes


def _run(args):
    nodes = [n.strip() for n in args.nodes.split(',') if n.strip()] if args.nodes else list(SUITE)
    unknown = sorted(set(nodes) - set(SUITE) - {'bag_replayer'})
    if unknown:
        raise InputError(f'unknown node {unknown[0]}; the suite is {", ".join(SUITE)}')
    extra = [a for p in args.param for a in ('-p', p)]
    procs = start_suite(nodes, args.params, args.log_dir, extra)
    print(f'graspq up: started {", ".join(f"{n} (pid {p.pid})" for n, p in procs)}; '
          'Ctrl-C stops', file=sys.stderr)
    stopping = {'flag': False}

    def _stop(signum, frame):
        stopping['flag'] = True

    signal.signal(signal.SIGINT, _stop)
    signal.signal(signal.SIGTERM, _stop)
    status = 0
    while not stopping['flag']:
        dead = [(n, p.returncode) for n, p in procs if p.poll() is not None]
        if dead:
            print(f'graspq up: {dead[0][0]} exited with {dead[0][1]}; stopping the suite',
                  file=sys.stderr)
            status = 1
            break
        time.sleep(0.2)
    codes = stop_suite(procs, args.grace)
    print('graspq up: stopped ' + ', '.join(f'{n}={c}' for n, c in codes.items()), file=sys.stderr)
    return status


def register(subparsers):
    parser = subparsers.add_parser('up', help='start the node suite (separate processes)',
                                   description=__doc__.split('\n\n')[0])
    parser.add_argument('--nodes', help=f'comma-separated subset (default: {",".join(SUITE)})')
    parser.add_argument('--params', help='ROS parameter file (default: the installed '
                                         'graspq_nodes/config/graspq.yaml)')
    parser.add_argument('--log-dir', help='write each node\'s output to DIR/<node>.log')
    parser.add_argument('-p', '--param', action='append', default=[], metavar='NODE:NAME:=VALUE',
                        help='override a parameter, e.g. success_predictor:model:=/path/model')
    parser.add_argument('--grace', type=float, default=10.0, help='seconds to wait on Ctrl-C')
    parser.set_defaults(func=_run)
