"""``graspq up``: start the whole node suite as separate processes; Ctrl-C stops it cleanly.

The stand-in for ``ros2 launch graspq_nodes graspq.launch.py`` on machines without launch. Each
node is started as ``<prefix>/lib/graspq_nodes/<node> --ros-args -r __ns:=<namespace>
--params-file <file>``, resolved through the ament index like ``graspq run``, in the namespace
``/graspq`` unless ``--namespace`` says otherwise (so two suites can share one graph).

Faults: a node that exits on its own is restarted (at most ``--max-restarts`` times per node,
each logged; past that the suite stops with status 1). Every node gets SIGTERM when ``graspq up``
dies, however it dies (parent-death signal), so no node outlives it. On SIGINT / SIGTERM / SIGHUP
every node gets SIGINT and is waited for (killed after ``--grace`` seconds).
"""

import ctypes
import os
import signal
import subprocess
import sys
import time
from typing import Any

from graspq_core.cli.run import find_executable, package_prefix
from graspq_core.errors import InputError
from graspq_core.cli.ranges import SECONDS, integer

SUITE = ('object_tracker', 'candidate_generator', 'metric_evaluator', 'success_predictor',
         'grasp_ranker', 'grasp_executor')
#: Nodes started only when asked (``--nodes`` or ``--with``): the bag replayer, and the simulated
#: robot driver (joint states and trajectories, /clock) for an executor commanding a robot over ROS.
OPTIONAL = ('bag_replayer', 'sim_driver')
NODES = SUITE + OPTIONAL
DEFAULT_NAMESPACE = '/graspq'
_PR_SET_PDEATHSIG = 1


def default_params_file():
    return os.path.join(package_prefix('graspq_nodes'), 'share', 'graspq_nodes', 'config',
                        'graspq.yaml')


def check_namespace(namespace):
    """A ROS namespace: absolute, segments of letters, digits and underscores."""
    import re
    if not re.fullmatch(r'/([A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*)?', namespace or ''):
        raise InputError(f'--namespace must look like /name or /a/b, got {namespace!r}')
    return namespace


def _die_with_parent(parent):
    """preexec_fn: SIGTERM this child when the parent dies (Linux), even by SIGKILL."""
    try:
        prctl = ctypes.CDLL(None, use_errno=True).prctl  # looked up before the fork
    except (OSError, AttributeError):
        return None

    def setup():
        prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
        if os.getppid() != parent:  # the parent died before prctl took effect
            os.kill(os.getpid(), signal.SIGTERM)
    return setup


def _split_overrides(extra_args):
    """(per-node {node: {NAME: VALUE}}, arguments for every node).

    ``-p NODE:NAME:=VALUE`` is how ROS names a node's parameter on a shared command line, but rcl
    matches NODE against the fully qualified name (which a namespace changes), and a ``-p`` loses
    against a ``/**/NODE`` key of the parameter file. So each such override, and each plain
    ``-p NAME:=VALUE``, goes into a parameter file of the node's own, keyed by its fully
    qualified name (the most specific match), passed after the suite's file. Values are YAML,
    as rcl reads them.
    """
    import yaml
    per_node: dict[str, dict[str, Any]] = {}
    common: dict[str, Any] = {}
    args = list(extra_args)
    rest_args = []
    i = 0
    while i < len(args):
        a = args[i]
        if a == '-p' and i + 1 < len(args):
            head, sep, rest = args[i + 1].partition(':')
            target, text = (head, rest) if sep and head in NODES and not rest.startswith('=') \
                else (None, args[i + 1])
            name, sep, value = text.partition(':=')
            if not sep or not name:
                raise InputError(f'-p {args[i + 1]}: expected [NODE:]NAME:=VALUE')
            try:
                parsed = yaml.safe_load(value) if value else ''
            except yaml.YAMLError:
                parsed = value
            (per_node.setdefault(target, {}) if target else common)[name] = parsed
            i += 2
            continue
        rest_args.append(a)
        i += 1
    for node in NODES:
        if common:
            per_node[node] = {**common, **per_node.get(node, {})}
    return per_node, rest_args


class Suite:
    """The suite's processes: start, watch (restart the dead, bounded), stop."""

    def __init__(self, nodes=SUITE, params_file=None, log_dir=None, extra_args=(),
                 namespace=DEFAULT_NAMESPACE, max_restarts=3, log=None):
        self.nodes = list(nodes)
        self.params_file = params_file or default_params_file()
        if not os.path.isfile(self.params_file):
            raise InputError(f'parameter file {self.params_file} does not exist')
        self.log_dir = log_dir
        self.namespace = check_namespace(namespace)
        self.per_node, self.common = _split_overrides(extra_args)
        self._override_dir = None
        self.max_restarts = max_restarts
        self.restarts = {n: 0 for n in self.nodes}
        self.procs = {}
        self.log = log or (lambda text: print(f'graspq up: {text}', file=sys.stderr, flush=True))

    def _overrides_file(self, name):
        import tempfile

        import yaml
        if self._override_dir is None:
            self._override_dir = tempfile.mkdtemp(prefix='graspq_up_')
        path = os.path.join(self._override_dir, f'{name}.yaml')
        fqn = f'{self.namespace.rstrip("/")}/{name}'
        with open(path, 'w') as f:
            yaml.safe_dump({fqn: {'ros__parameters': self.per_node[name]}}, f)
        return path

    def argv(self, name):
        extra = (['--params-file', self._overrides_file(name)] if self.per_node.get(name)
                 else [])
        return [find_executable('graspq_nodes', name), '--ros-args',
                '-r', f'__ns:={self.namespace}', '--params-file', self.params_file, *extra,
                *self.common]

    def start(self, name):
        out = None
        if self.log_dir:
            os.makedirs(self.log_dir, exist_ok=True)
            out = open(os.path.join(self.log_dir, f'{name}.log'), 'ab')
        try:
            self.procs[name] = subprocess.Popen(
                self.argv(name), stdout=out, stderr=subprocess.STDOUT if out else None,
                start_new_session=True, preexec_fn=_die_with_parent(os.getpid()))
        finally:
            if out is not None:
                out.close()  # the child has its own copy
        return self.procs[name]

    def start_all(self):
        for name in self.nodes:
            self.start(name)
        return self

    def watch(self):
        """Restart nodes that exited. Returns False once one has used up its restarts."""
        for name, p in list(self.procs.items()):
            code = p.poll()
            if code is None:
                continue
            if self.restarts[name] >= self.max_restarts:
                self.log(f'{name} exited with {code}; restarted {self.restarts[name]} times '
                         'already, stopping the suite')
                return False
            self.restarts[name] += 1
            self.log(f'{name} exited with {code}; restarting it '
                     f'({self.restarts[name]} of {self.max_restarts})')
            self.log(f'restarted {name} (pid {self.start(name).pid})')
        return True

    def stop(self, grace=10.0):
        """SIGINT every node, wait up to ``grace`` s, then SIGKILL the rest. Returns exit codes."""
        codes = stop_suite(list(self.procs.items()), grace)
        if self._override_dir:
            import shutil
            shutil.rmtree(self._override_dir, ignore_errors=True)
        return codes


def start_suite(nodes=SUITE, params_file=None, log_dir=None, extra_args=(),
                namespace=DEFAULT_NAMESPACE):
    """Start the nodes (no restarts); returns a list of (name, Popen) for :func:`stop_suite`
    (the nodes' override files are left in a temporary folder)."""
    suite = Suite(nodes, params_file, log_dir, extra_args, namespace).start_all()
    return list(suite.procs.items())


def stop_suite(procs, grace=10.0):
    """SIGINT every node, wait up to ``grace`` s, then SIGKILL the rest. Returns exit codes."""
    for _, p in procs:
        if p.poll() is None:
            try:
                os.killpg(p.pid, signal.SIGINT)
            except ProcessLookupError:
                pass
    end = time.monotonic() + grace
    codes = {}
    for name, p in procs:
        try:
            codes[name] = p.wait(max(0.1, end - time.monotonic()))
        except subprocess.TimeoutExpired:
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            codes[name] = p.wait()
    return codes


def _run(args):
    nodes = [n.strip() for n in args.nodes.split(',') if n.strip()] if args.nodes else list(SUITE)
    for extra_node in (n.strip() for n in (args.with_nodes or '').split(',')):
        if extra_node and extra_node not in nodes:
            nodes.append(extra_node)
    unknown = sorted(set(nodes) - set(NODES))
    if unknown:
        raise InputError(f'unknown node {unknown[0]}; the suite is {", ".join(SUITE)} '
                         f'(optional: {", ".join(OPTIONAL)})')
    if args.max_restarts < 0:
        raise InputError('--max-restarts must be >= 0')
    extra = []
    if args.backend == 'ros':
        # the executor drives sim_driver through the controller topics; the driver simulates
        # the executor's object and hand (the user's -p come after these and win)
        if 'sim_driver' not in nodes:
            nodes.append('sim_driver')
        extra += ['-p', 'grasp_executor:backend:=ros',
                  '-p', 'grasp_executor:place_service:=sim_driver/place_object']
        for p in args.param:
            for name in ('object_id', 'hand', 'orientation_id'):
                if p.startswith(f'grasp_executor:{name}:='):
                    extra += ['-p', 'sim_driver:' + p.split(':', 1)[1]]
    extra += [a for p in args.param for a in ('-p', p)]
    if args.data_dir:
        dirs = [os.path.abspath(d) for d in args.data_dir]
        missing = [d for d in dirs if not os.path.isdir(d)]
        if missing:
            raise InputError(f'--data-dir {missing[0]} is not a folder')
        extra += ['-p', 'data_dirs:=[' + ','.join(f"'{d}'" for d in dirs) + ']']
    suite = Suite(nodes, args.params, args.log_dir, extra, args.namespace, args.max_restarts)
    for name in nodes:
        suite.argv(name)  # every executable resolves before anything starts
    stopping = {'signal': None}

    def _stop(signum, frame):
        stopping['signal'] = signum

    for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(s, _stop)
    suite.start_all()
    print(f'graspq up: started {", ".join(f"{n} (pid {p.pid})" for n, p in suite.procs.items())}'
          f' in {suite.namespace}; Ctrl-C stops', file=sys.stderr, flush=True)
    status = 0
    while stopping['signal'] is None:
        if not suite.watch():
            status = 1
            break
        time.sleep(0.2)
    codes = suite.stop(args.grace)
    print('graspq up: stopped ' + ', '.join(f'{n}={c}' for n, c in codes.items()),
          file=sys.stderr, flush=True)
    return status


def register(subparsers):
    parser = subparsers.add_parser('up', help='start the node suite (separate processes)',
                                   description=__doc__.split('\n\n')[0])
    parser.add_argument('--nodes', help=f'comma-separated subset (default: {",".join(SUITE)})')
    parser.add_argument('--with', dest='with_nodes', metavar='NODES',
                        help=f'comma-separated optional nodes started besides the others '
                             f'({",".join(OPTIONAL)})')
    parser.add_argument('--params', help='ROS parameter file (default: the installed '
                                         'graspq_nodes/config/graspq.yaml; use /**/NODE: keys so '
                                         'that they match under any namespace)')
    parser.add_argument('--namespace', default=DEFAULT_NAMESPACE,
                        help='ROS namespace of every node (default /graspq)')
    parser.add_argument('--data-dir', action='append', default=[], metavar='DIR',
                        help='a folder hands, meshes and models may be loaded from (repeatable; '
                             'default: built-ins only)')
    parser.add_argument('--log-dir', help='write each node\'s output to DIR/<node>.log')
    parser.add_argument('-p', '--param', action='append', default=[], metavar='NODE:NAME:=VALUE',
                        help='override a parameter, e.g. success_predictor:model:=/path/model')
    parser.add_argument('--backend', choices=('sim', 'ros'), default='sim',
                        help="the executor's robot: 'sim' (simulated in the executor, the "
                             "default) or 'ros' (driven through controller topics; starts "
                             'sim_driver, graspq\'s pybullet robot behind those topics)')
    parser.add_argument('--grace', type=SECONDS, default=10.0, help='seconds to wait on Ctrl-C')
    parser.add_argument('--max-restarts', type=integer(0), default=3,
                        help='restarts per node before the suite stops (default 3)')
    parser.set_defaults(func=_run)
