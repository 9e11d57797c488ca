"""The local engine: a process pool on this machine (the default of every parallel command).

An engine runs ``fn(task)`` for many tasks. Workers are started with ``spawn`` (a forked child
would inherit the caller's threads and pybullet clients) and each runs ``initializer(*initargs)``
once, which is where a worker loads what all its tasks share (objects, hands, worlds). With one
job, or a single task, everything runs in the calling process: no pool is worth its start-up
(about a second to spawn workers that import numpy, scipy and pybullet).

>>> with LocalEngine(jobs=2, initializer=init, initargs=(settings,)) as engine:
...     for index, result in engine.as_completed(run_one, tasks):
...         write(result)

Every task is timed on its worker (:mod:`graspq_core.engine.stats`); :meth:`LocalEngine.summary`
gives per-worker throughput and the overhead per task.
"""

import multiprocessing
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures import as_completed as _futures_completed
from concurrent.futures.process import BrokenProcessPool

from graspq_core.engine.stats import TaskLog, timed_call
from graspq_core.errors import GraspqError, InputError


class EngineUnavailable(GraspqError):
    """The workers could not be started (e.g. a script without an ``if __name__ ==
    '__main__'`` guard cannot start spawn workers), or too many of them died."""


def default_jobs(jobs=None):
    """The number of workers: ``jobs``, or every core when None; at least 1."""
    jobs = (os.cpu_count() or 1) if jobs is None else int(jobs)
    if jobs < 1:
        raise InputError(f'jobs must be >= 1, got {jobs}')
    return jobs


def progress(total=None, desc=None, unit='it', enabled=True, iterable=None):
    """The progress bar of every long command: tqdm on stderr, hidden when not a terminal or
    when ``enabled`` is False; iterate over it when ``iterable`` is given."""
    from tqdm import tqdm
    return tqdm(iterable, total=total, desc=desc, unit=unit, file=sys.stderr,
                disable=None if enabled else True)


def _units(weight, result):
    return 1.0 if weight is None else float(weight(result))


class LocalEngine:
    """A pool of worker processes on this machine, or this process for one job.

    Parameters
    ----------
    jobs : int or None, workers (None: every core)
    initializer : callable or None, run once in every worker (and in this process when it runs
        the tasks itself) before its first task
    initargs : tuple, its arguments (picklable)
    """

    name = 'local'

    def __init__(self, jobs=None, initializer=None, initargs=()):
        self.jobs = default_jobs(jobs)
        self.initializer = initializer
        self.initargs = tuple(initargs)
        self._pool = None
        self._initialized_here = False
        self.log = TaskLog()
        self.log.shared_clock = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def summary(self, units='tasks', batch=None):
        """Per-worker throughput and overhead of the tasks run so far
        (:meth:`graspq_core.engine.stats.TaskLog.summary`)."""
        return self.log.summary(self.name, self.jobs, units, batch)

    def close(self):
        """Stop the workers (waiting for running tasks)."""
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None

    @property
    def started(self):
        """True when worker processes are running."""
        return self._pool is not None

    def worker_pids(self):
        """Process ids of the running workers (empty when none run)."""
        return [] if self._pool is None else list(self._pool._processes)

    def _in_process(self, n_tasks):
        return self.jobs == 1 or (n_tasks <= 1 and self._pool is None)

    def _init_here(self):
        if self.initializer is not None and not self._initialized_here:
            self.initializer(*self.initargs)
        self._initialized_here = True

    def _executor(self):
        if self._pool is None:
            self._pool = ProcessPoolExecutor(
                self.jobs, mp_context=multiprocessing.get_context('spawn'),
                initializer=self.initializer, initargs=self.initargs)
        return self._pool

    def submit(self, fn, *args):
        """A future of ``fn(*args)`` on a worker (starting the pool if needed)."""
        try:
            return self._executor().submit(fn, *args)
        except BrokenProcessPool as exc:
            self._pool = None
            raise EngineUnavailable(f'the worker processes could not start ({exc})') from None

    def as_completed(self, fn, tasks, weight=None):
        """Yield ``(index, fn(task))`` as each task finishes (in order when run in process).

        ``weight(result)``, when given, is the task's number of work units (e.g. tries) for the
        per-worker throughput of :meth:`summary`.
        """
        tasks = list(tasks)
        batch = self.log.begin_batch()
        try:
            if self._in_process(len(tasks)):
                self._init_here()
                for i, task in enumerate(tasks):
                    result, info = timed_call(fn, task)
                    self.log.add(batch, info, _units(weight, result))
                    yield i, result
                return
            futures = {self.submit(timed_call, fn, task): i for i, task in enumerate(tasks)}
            try:
                for future in _futures_completed(futures):
                    result, info = future.result()
                    self.log.add(batch, info, _units(weight, result))
                    yield futures[future], result
            except BrokenProcessPool as exc:
                self._pool = None
                raise EngineUnavailable(f'a worker process died ({exc})') from None
            finally:
                for future in futures:
                    future.cancel()
        finally:
            self.log.end_batch()

    def map(self, fn, tasks, weight=None):
        """Yield ``fn(task)`` for every task, in task order (:meth:`as_completed`, reordered)."""
        done, following = {}, 0
        for i, result in self.as_completed(fn, tasks, weight):
            done[i] = result
            while following in done:
                yield done.pop(following)
                following += 1
