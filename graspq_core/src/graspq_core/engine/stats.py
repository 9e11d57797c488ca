"""What an engine measures: per task, which worker ran it, when, and for how long.

Every task runs through :func:`timed_call` on its worker, which returns the result with the
worker's label (``host:pid``) and the worker-clock times the task started and ended. The driver
keeps one :class:`TaskLog` per engine; :meth:`TaskLog.summary` turns it into the figures of a
command's ``--json`` summary:

``work_s``
    the time spent inside the task functions, all workers together.
``overhead_per_task_s``
    the mean gap between two consecutive tasks on the same worker within one batch (the worker
    had more work queued, so the gap is what the engine costs per task: sending the result
    back, receiving the next task, scheduling). Only worker clocks are compared with
    themselves, so the figure holds on a cluster whose machines' clocks differ.
``overhead_share``
    ``overhead_per_task_s`` over the mean work per task.
``idle_share``
    1 - work / (workers x wall): everything else, i.e. start-up, the tail of a batch where some
    workers have nothing left, the driver's own stalls.
``cpu_share``
    the workers' CPU time over their work time: below 1 when other processes share the cores
    (or a task waits on I/O), so that figures taken on a busy machine can be read.
``per_worker``
    tasks, work units (e.g. ``tries`` with ``units='tries'``) and their rate per hour of each worker
    over the engine's wall time.
"""

import os
import socket
import time
from dataclasses import dataclass

#: this process's worker label, set on first use
_LABEL: list[str] = []


def worker_label():
    """``host:pid`` of this process."""
    if not _LABEL:
        _LABEL.append(f'{socket.gethostname()}:{os.getpid()}')
    return _LABEL[0]


def timed_call(fn, task):
    """``(fn(task), (worker label, start, end, work seconds, CPU seconds))`` (start / end: this
    worker's wall clock, work: its monotonic clock, CPU: its process time)."""
    start, t0, c0 = time.time(), time.perf_counter(), time.process_time()
    result = fn(task)
    work = time.perf_counter() - t0
    return result, (worker_label(), start, start + work, work, time.process_time() - c0)


@dataclass
class TaskRecord:
    """One finished task: its batch (one ``map`` / ``as_completed`` call), worker, times (the
    worker's clock), work seconds and work units (1 unless the caller weighs its tasks)."""

    batch: int
    worker: str
    start: float
    end: float
    work_s: float
    units: float = 1.0
    cpu_s: float = 0.0


class TaskLog:
    """Records of the tasks of one engine, and the wall time of its batches (from the first
    task handed out, workers' start-up included, to the last result taken)."""

    #: True when the workers' clocks are the driver's (a pool on this machine)
    shared_clock = False

    def __init__(self):
        self.records = []
        self.walls = {}
        self.batches = 0
        self.retried = 0
        self.workers_lost = 0
        self.startup_s = None
        self._batch_start = None

    @property
    def wall_s(self):
        return sum(self.walls.values())

    def begin_batch(self):
        self.batches += 1
        self._batch_start = (time.perf_counter(), time.time())
        return self.batches

    def end_batch(self):
        if self._batch_start is not None:
            self.walls[self.batches] = time.perf_counter() - self._batch_start[0]
            self._batch_start = None

    def add(self, batch, info, units=1.0):
        worker, start, end, work, cpu = info
        if self.startup_s is None and self.shared_clock and self._batch_start is not None:
            # workers on this machine: the first task's start tells when the pool was up
            self.startup_s = max(0.0, start - self._batch_start[1])
        self.records.append(TaskRecord(batch, worker, start, end, work, float(units), cpu))

    def summary(self, engine='local', jobs=None, units='tasks', batch=None):
        """A JSON-ready dict (see the module docstring); ``batch``: of that batch only."""
        records = [r for r in self.records if batch is None or r.batch == batch]
        wall = self.wall_s if batch is None else self.walls.get(batch, 0.0)
        work = sum(r.work_s for r in records)
        by_worker: dict[str, list] = {}
        for r in records:
            by_worker.setdefault(r.worker, []).append(r)
        gaps = []
        for rows in by_worker.values():
            rows = sorted(rows, key=lambda r: (r.batch, r.start))
            for a, b in zip(rows, rows[1:]):
                if a.batch == b.batch:
                    gaps.append(max(0.0, b.start - a.end))
        per_task = work / len(records) if records else 0.0
        overhead = sum(gaps) / len(gaps) if gaps else 0.0
        workers = len(by_worker)
        per_worker = []
        for name, rows in sorted(by_worker.items()):
            busy = sum(r.work_s for r in rows)
            cpu = sum(r.cpu_s for r in rows)
            entry = {'worker': name, 'tasks': len(rows), 'work_s': busy,
                     'busy_share': busy / wall if wall > 0 else 0.0,
                     'cpu_share': cpu / busy if busy > 0 else 0.0}
            entry.update(_rates(units, len(rows), sum(r.units for r in rows), wall))
            per_worker.append(entry)
        cpu = sum(r.cpu_s for r in records)
        out = {'engine': engine, 'jobs': jobs, 'workers': workers, 'tasks': len(records),
               'wall_s': wall, 'work_s': work, 'work_per_task_s': per_task, 'cpu_s': cpu,
               'cpu_share': cpu / work if work > 0 else 0.0,
               'overhead_per_task_s': overhead,
               'overhead_share': overhead / per_task if per_task > 0 else 0.0,
               'idle_share': (1.0 - work / (workers * wall)) if workers and wall > 0 else 0.0,
               'startup_s': self.startup_s, 'retried': self.retried,
               'workers_lost': self.workers_lost}
        out.update(_rates(units, len(records), sum(r.units for r in records), wall))
        out['per_worker'] = per_worker
        return out


def _rates(name, tasks, units, wall):
    """tasks_per_hour, and ``<name>`` / ``<name>_per_hour`` for units other than tasks."""
    hours = wall / 3600.0
    out = {'tasks_per_hour': tasks / hours if hours > 0 else 0.0}
    if name != 'tasks':
        out[name] = units
        out[f'{name}_per_hour'] = units / hours if hours > 0 else 0.0
    return out
