"""One way to fan work out: the engine and progress bar every parallel command uses.

An engine runs ``fn(task)`` for many tasks on workers that each ran ``initializer(*initargs)``
once (where a worker loads what all its tasks share: objects, hands, worlds):

``local`` (:class:`~graspq_core.engine.local.LocalEngine`, the default)
    a process pool on this machine (``spawn``), or this process for one job.
``ray`` (:class:`~graspq_core.engine.ray.RayEngine`)
    Ray actors on a cluster or a local Ray instance (``pip install 'graspq-core[ray]'``);
    Ray is imported only when this engine is chosen.

Both have ``as_completed(fn, tasks)`` (``(index, result)`` as tasks finish), ``map(fn, tasks)``
(results in task order), ``submit(fn, *args)`` (a future), ``close()``, and ``summary()``
(per-worker throughput and overhead per task, :mod:`graspq_core.engine.stats`). Commands build
theirs with :func:`make_engine` from the ``--engine`` / ``--address`` options that
:func:`add_engine_arguments` adds to their parser:

>>> with make_engine(choice, jobs, initializer=init, initargs=(settings,)) as engine:
...     for index, result in engine.as_completed(run_one, tasks):
...         write(result)
"""

from dataclasses import dataclass

from graspq_core.engine.local import EngineUnavailable, LocalEngine, default_jobs, progress
from graspq_core.errors import InputError

#: the engines ``--engine`` takes
ENGINES = ('local', 'ray')

__all__ = ['ENGINES', 'EngineChoice', 'EngineUnavailable', 'LocalEngine', 'add_engine_arguments',
           'as_choice', 'default_jobs', 'engine_choice', 'make_engine', 'progress', 'summary_line']


@dataclass(frozen=True)
class EngineChoice:
    """Which engine a command uses: ``name`` ('local' | 'ray') and, for Ray, the cluster
    ``address`` (None: ``$RAY_ADDRESS`` when set, else a Ray instance on this machine;
    'auto'; 'local'; HOST:PORT; ray://HOST:PORT)."""

    name: str = 'local'
    address: str | None = None

    def __post_init__(self):
        if self.name not in ENGINES:
            raise InputError(f'unknown engine {self.name!r} (known: {", ".join(ENGINES)})')
        if self.address is not None and self.name != 'ray':
            raise InputError('--address is for --engine ray')


def as_choice(engine=None, address=None):
    """An :class:`EngineChoice` from a choice, an engine name or None (local)."""
    if isinstance(engine, EngineChoice):
        return engine
    return EngineChoice(engine or 'local', address)


def make_engine(engine=None, jobs=None, address=None, initializer=None, initargs=(), limit=None):
    """The engine of a command.

    Parameters
    ----------
    engine : EngineChoice, 'local', 'ray' or None (local)
    jobs : int or None, workers (None: every core here, every CPU of a Ray cluster)
    address : str or None, the Ray cluster when ``engine`` is a name
    initializer, initargs : run once per worker (a Ray actor's construction)
    limit : int or None, at most this many workers (e.g. the number of tasks)

    Returns
    -------
    LocalEngine or RayEngine
    """
    choice = as_choice(engine, address)
    if jobs is not None and int(jobs) < 1:
        raise InputError(f'--jobs must be at least 1, got {jobs}')
    if choice.name == 'local':
        jobs = default_jobs(jobs)
        if limit is not None:
            jobs = max(1, min(jobs, int(limit)))
        return LocalEngine(jobs, initializer, initargs)
    from graspq_core.engine.ray import RayEngine
    if jobs is not None and limit is not None:
        jobs = max(1, min(int(jobs), int(limit)))
    return RayEngine(jobs, initializer, initargs, address=choice.address)


def add_engine_arguments(parser, jobs=True):
    """Add ``--engine local|ray`` and ``--address ADDR`` (and ``--jobs N`` when ``jobs``) to a
    command's parser; :func:`engine_choice` reads them back."""
    parser.add_argument('--engine', choices=ENGINES, default='local',
                        help='where the work runs: local (default, a process pool here) or ray '
                             '(a Ray cluster; pip install graspq-core[ray])')
    parser.add_argument('--address', default=None, metavar='ADDR',
                        help='Ray cluster for --engine ray: HOST:PORT, ray://HOST:PORT, auto '
                             "(RAY_ADDRESS or this machine's ray start) or local (a new Ray "
                             'instance here); default: RAY_ADDRESS when set, else local')
    if jobs:
        parser.add_argument('--jobs', type=int, default=None,
                            help='workers (default: all cores; with --engine ray: all CPUs of '
                                 'the cluster)')


def engine_choice(args):
    """The :class:`EngineChoice` of parsed arguments (see :func:`add_engine_arguments`)."""
    return EngineChoice(getattr(args, 'engine', None) or 'local', getattr(args, 'address', None))



def summary_line(summary, units='tasks'):
    """One line of an engine summary (:meth:`LocalEngine.summary`) for a command's text output."""
    rate = summary.get(f'{units}_per_hour', summary['tasks_per_hour'])
    workers = ', '.join(f"{w['worker']} {w.get(f'{units}_per_hour', w['tasks_per_hour']):.0f}/h"
                        for w in summary['per_worker'])
    return (f"engine {summary['engine']}: {summary['workers']} workers, {rate:.0f} {units}/h "
            f"({workers}); overhead {1e3 * summary['overhead_per_task_s']:.1f} ms per task "
            f"({100 * summary['overhead_share']:.2f} % of its work)"
            + (f", {summary['retried']} tasks retried" if summary['retried'] else ''))
