"""The Ray engine: the same interface as :class:`~graspq_core.engine.local.LocalEngine`, on a Ray
cluster (or a Ray instance on this machine).

Workers are Ray actors, one CPU each, long-lived: each runs the engine's ``initializer`` once
when it is constructed (where a worker loads its pybullet world, hands and objects) and then
task after task. The initializer's arguments go into Ray's object store once and every actor
receives them by reference; an initializer may define ``initializer.portable(*initargs)``, the
arguments to ship to machines that do not share the driver's files (loaded objects and hands
instead of their names or paths), which this engine calls once in the driver. Hands and objects
themselves travel with their files (:mod:`graspq_core.engine.shipping`).

Scheduling is the driver's: each actor has at most ``depth`` (2) tasks in flight while more
than one task per actor is waiting, so a worker never waits for the driver between two tasks;
results are yielded as they finish, and the caller (the driver) writes them. A worker that dies
(its process killed, its machine gone) fails the tasks it held; they are sent again to the other
workers and a replacement actor is started, so every task yields exactly once. A task that kills
``max_attempts`` (3) workers in a row stops the run with :class:`EngineUnavailable`.

Ray is imported only when this engine starts; without it, or with an unreachable cluster, it
raises an :class:`~graspq_core.errors.InputError` of one line.
"""

import collections
import concurrent.futures
import os
import socket
import time
import weakref
from typing import Any

from graspq_core.engine import shipping
from graspq_core.engine.local import EngineUnavailable, _units
from graspq_core.engine.stats import TaskLog, timed_call, worker_label
from graspq_core.errors import InputError

#: What ``--address`` takes besides HOST:PORT and ray://HOST:PORT.
LOCAL, AUTO = 'local', 'auto'
#: The object store of a Ray instance this engine starts on this machine (bytes).
LOCAL_OBJECT_STORE = 512 * 1024 ** 2
#: the RayEngines of this process that have started (for monitoring and tests)
_LIVE: weakref.WeakSet['RayEngine'] = weakref.WeakSet()


def live_engines():
    """The started RayEngines of this process."""
    return list(_LIVE)


def _import_ray():
    try:
        import ray
    except ImportError:
        raise InputError("--engine ray needs Ray: pip install 'graspq-core[ray]' (make setup "
                         'installs it)') from None
    return ray


def resolve_address(address=None):
    """The address to connect to: ``address``, else ``$RAY_ADDRESS`` when set, else 'local' (a
    new Ray instance on this machine)."""
    if address:
        return str(address)
    return os.environ.get('RAY_ADDRESS') or LOCAL


def _check_reachable(address, timeout=5.0):
    """One-line InputError unless HOST:PORT (or ray://HOST:PORT) accepts a TCP connection."""
    target = address.split('://', 1)[-1]
    host, _, port = target.rpartition(':')
    if not host or not port.isdigit():
        raise InputError(f'--address takes HOST:PORT, ray://HOST:PORT, auto or local, '
                         f'got {address!r}')
    try:
        socket.create_connection((host.strip('[]'), int(port)), timeout=timeout).close()
    except OSError as exc:
        raise InputError(f'no Ray cluster at {address} ({exc.strerror or exc})') from None


def connect(address=None, num_cpus=None):
    """Connect this process to Ray once (later engines reuse the connection).

    An address of 'local' starts a Ray instance on this machine (every core, or ``num_cpus``;
    its services listen on the loopback interface only when Ray was not imported before); 'auto'
    joins the cluster of ``$RAY_ADDRESS`` or of ``ray start`` on this machine; HOST:PORT or
    ray://HOST:PORT joins that cluster. Already connected (e.g. by a test), nothing is done.
    """
    import sys
    address = resolve_address(address)
    loaded = sys.modules.get('ray')
    if loaded is not None and loaded.is_initialized():
        return loaded
    if address == LOCAL and loaded is None:
        # single-machine mode: Ray's services bind 127.0.0.1 instead of the network interface
        os.environ.setdefault('RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER', '0')
    ray = _import_ray()
    if address not in (LOCAL, AUTO):
        _check_reachable(address)
    kwargs: dict[str, Any] = {'include_dashboard': False, 'log_to_driver': False,
                              'configure_logging': False}
    if address == LOCAL:
        kwargs.update(num_cpus=max(int(num_cpus or 0), os.cpu_count() or 1),
                      object_store_memory=LOCAL_OBJECT_STORE)
    try:
        ray.init(address=address, **kwargs)
    except (ConnectionError, RuntimeError, ValueError) as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise InputError(f'cannot connect to Ray at {address}: {first}') from None
    return ray


def cluster_cpus(ray):
    """CPUs of the connected cluster (at least 1)."""
    return max(1, int(ray.cluster_resources().get('CPU', 1)))


class _Worker:
    """The actor: runs the initializer once, then tasks."""

    def __init__(self, initializer, initargs):
        if initializer is not None:
            initializer(*initargs)

    def ready(self):
        return worker_label(), os.getpid()

    def call(self, fn, task):
        return timed_call(fn, task)


class RayEngine:
    """Ray actors as workers (see the module docstring).

    Parameters
    ----------
    jobs : int or None, actors (None: every CPU of the cluster)
    initializer, initargs : as :class:`~graspq_core.engine.local.LocalEngine` (run once per actor)
    address : str or None, see :func:`connect` (None: ``$RAY_ADDRESS``, else a local instance)
    depth : int, tasks in flight per actor
    max_attempts : int, workers a task may lose before the run stops
    """

    name = 'ray'

    def __init__(self, jobs=None, initializer=None, initargs=(), address=None, depth=2,
                 max_attempts=3):
        if jobs is not None and int(jobs) < 1:
            raise InputError(f'jobs must be >= 1, got {jobs}')
        self.requested_jobs = None if jobs is None else int(jobs)
        self.jobs = self.requested_jobs
        self.initializer = initializer
        self.initargs = tuple(initargs)
        self.address = address
        self.depth = max(1, int(depth))
        self.max_attempts = max(1, int(max_attempts))
        self.log = TaskLog()
        self._ray: Any = None
        self._args_ref = None
        self._actor_class: Any = None
        self._slots = []          # per slot: dict handle, pid, label, generation, load, alive
        self._pending = {}        # ObjectRef -> (slot, its generation then, index, task)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- workers -----------------------------------------------------------------------------
    @property
    def started(self):
        """True when actors are running."""
        return any(s['alive'] for s in self._slots)

    def worker_pids(self):
        """Process ids of the live actors that are up (on their machines)."""
        return [s['pid'] for s in self._slots if s['alive'] and self._started(s, timeout=0)]

    def workers(self):
        """``host:pid`` of the live actors that are up."""
        return [s['label'] for s in self._slots if s['alive'] and self._started(s, timeout=0)]

    def start(self, workers=None, wait=False):
        """Connect, ship the initializer's arguments and start ``workers`` actors (default
        ``jobs``), returning once one of them is up (``wait``: all of them); returns self.
        Called by the first batch when not called before."""
        t0 = time.perf_counter()
        if self._ray is None:
            self._ray = connect(self.address, self.requested_jobs)
            shipping.register(self._ray)
            if self.jobs is None:
                self.jobs = cluster_cpus(self._ray)
            args = self.initargs
            portable = getattr(self.initializer, 'portable', None)
            if portable is not None:
                args = tuple(portable(*args))
            self._args_ref = self._ray.put(args)
            self._actor_class = self._ray.remote(num_cpus=1, max_restarts=0,
                                                 max_task_retries=0)(_Worker)
        _LIVE.add(self)
        assert self.jobs is not None  # known from the first connection on
        want = min(self.jobs, self.jobs if workers is None else max(1, int(workers)))
        new = []
        while sum(s['alive'] for s in self._slots) < want:
            new.append(self._new_slot())
        if new:
            # tasks start as soon as one actor is up; the others join when they are (a cluster
            # with fewer free CPUs than workers runs with those it has)
            self._ray.wait([s['ready'] for s in new], num_returns=len(new) if wait else 1)
            for slot in new:
                self._started(slot, timeout=None if wait else 0)
            if self.log.startup_s is None:
                self.log.startup_s = time.perf_counter() - t0
        return self

    def _new_slot(self, slot=None):
        handle = self._actor_class.remote(self.initializer, self._args_ref)
        if slot is None:
            slot = {'generation': 0}
            self._slots.append(slot)
        slot.update(handle=handle, ready=handle.ready.remote(), pid=None, label=None, load=0,
                    alive=True, generation=slot['generation'] + 1)
        return slot

    def _started(self, slot, ref=None, timeout=None):
        """Whether a slot's actor is up (waiting ``timeout`` s for it, None: until it is)."""
        ready = slot.get('ready')
        if ready is None or (ref is not None and ref != ready):
            return ready is None
        ray = self._ray
        if timeout is not None and not ray.wait([ready], timeout=timeout)[0]:
            return False
        slot.pop('ready')
        try:
            slot['label'], slot['pid'] = ray.get(ready)
        except ray.exceptions.RayTaskError as exc:   # the initializer raised
            self.close()
            raise _cause(exc) from None
        except ray.exceptions.RayActorError as exc:
            self.close()
            raise EngineUnavailable(f'a Ray worker could not start: {_first_line(exc)}') \
                from None
        return True

    def _lose(self, slot):
        """Mark a slot's actor dead and start its replacement (which takes tasks once up)."""
        self.log.workers_lost += 1
        try:
            self._ray.kill(slot['handle'], no_restart=True)
        except Exception:  # noqa: BLE001 - already gone
            pass
        self._new_slot(slot)

    def close(self):
        """Stop the actors (tasks still running are abandoned). A Ray instance this process
        started stays up for the next engine and stops when the process exits."""
        for ref in list(self._pending):
            try:
                self._ray.cancel(ref)
            except Exception:  # noqa: BLE001 - closing is best effort: the task may be done
                pass
        self._pending.clear()
        for slot in self._slots:
            if slot['alive']:
                try:
                    self._ray.kill(slot['handle'], no_restart=True)
                except Exception:  # noqa: BLE001 - closing is best effort: the actor may be gone
                    pass
                slot['alive'] = False
        self._slots = []
        _LIVE.discard(self)

    def summary(self, units='tasks', batch=None):
        """Per-worker throughput and overhead of the tasks run so far."""
        return self.log.summary(self.name, self.jobs, units, batch)

    # -- tasks -------------------------------------------------------------------------------
    def _dispatch(self, fn, queue):
        """Give queued tasks to actors with room (see the module docstring)."""
        live = [s for s in self._slots if s['alive'] and self._started(s, timeout=0)]
        while queue and live:
            slot = min(live, key=lambda s: s['load'])
            if slot['load'] >= self.depth or (slot['load'] and len(queue) <= len(live)):
                return
            index, task = queue.popleft()
            ref = slot['handle'].call.remote(fn, task)
            slot['load'] += 1
            self._pending[ref] = (slot, slot['generation'], index, task)

    def _run(self, fn, tasks, weight):
        """Yield (index, result) as tasks finish, resubmitting the tasks of lost workers."""
        tasks = list(tasks)
        if not tasks:
            return
        batch = self.log.begin_batch()
        self.start(len(tasks))
        ray = self._ray
        queue = collections.deque(enumerate(tasks))
        attempts: collections.Counter = collections.Counter()
        try:
            while self._pending or queue:
                self._dispatch(fn, queue)
                starting = [s['ready'] for s in self._slots if s['alive'] and 'ready' in s]
                waitable = list(self._pending) + starting
                if not waitable:
                    raise EngineUnavailable('no Ray worker left')
                done, _ = ray.wait(waitable, num_returns=len(waitable), timeout=0)
                if not done:
                    done, _ = ray.wait(waitable, num_returns=1)
                finished = []
                for ref in done:
                    if ref not in self._pending:         # a replacement actor is up
                        for slot in self._slots:
                            self._started(slot, ref)
                        continue
                    slot, generation, index, task = self._pending.pop(ref)
                    current = slot['generation'] == generation
                    if current:
                        slot['load'] -= 1
                    try:
                        result, info = ray.get(ref)
                    except (ray.exceptions.RayActorError, ray.exceptions.WorkerCrashedError,
                            ray.exceptions.ObjectLostError) as exc:
                        if current:
                            self._lose(slot)
                        attempts[index] += 1
                        if attempts[index] >= self.max_attempts:
                            raise EngineUnavailable(
                                f'task {index} lost {attempts[index]} Ray workers '
                                f'(last: {_first_line(exc)})') from None
                        self.log.retried += 1
                        queue.appendleft((index, task))
                        continue
                    except ray.exceptions.RayTaskError as exc:
                        raise _cause(exc) from None
                    finished.append((index, result, info))
                # refill before the caller gets the results: workers go on while it writes them
                self._dispatch(fn, queue)
                for index, result, info in finished:
                    self.log.add(batch, info, _units(weight, result))
                    yield index, result
        finally:
            for ref in list(self._pending):
                slot, generation, _, _ = self._pending.pop(ref)
                try:
                    ray.cancel(ref)
                except Exception:  # noqa: BLE001 - an abandoned task may be done or lost already
                    pass
                if slot['generation'] == generation:
                    slot['load'] -= 1
            self.log.end_batch()

    def as_completed(self, fn, tasks, weight=None):
        """Yield ``(index, fn(task))`` as each task finishes."""
        yield from self._run(fn, tasks, weight)

    def map(self, fn, tasks, weight=None):
        """Yield ``fn(task)`` for every task, in task order (results that finish early wait)."""
        waiting, following = {}, 0
        for index, result in self._run(fn, tasks, weight):
            waiting[index] = result
            while following in waiting:
                yield waiting.pop(following)
                following += 1

    def submit(self, fn, *args):
        """A :class:`concurrent.futures.Future` of ``fn(*args)`` on the least loaded actor (no
        resubmission: a lost worker fails the future)."""
        self.start()
        slot = min((s for s in self._slots if s['alive']), key=lambda s: s['load'])
        future: concurrent.futures.Future = concurrent.futures.Future()
        inner = slot['handle'].call.remote(_call_args, (fn, args)).future()
        ray = self._ray

        def done(f):
            try:
                future.set_result(f.result()[0])
            except ray.exceptions.RayTaskError as exc:
                future.set_exception(_cause(exc))
            except Exception as exc:  # noqa: BLE001 - anything else is a lost worker
                future.set_exception(EngineUnavailable(f'a Ray worker died: {_first_line(exc)}'))

        inner.add_done_callback(done)
        return future


def _call_args(packed):
    fn, args = packed
    return fn(*args)


def _first_line(exc):
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__


def _cause(exc):
    """The exception a task raised, from Ray's wrapper."""
    cause = getattr(exc, 'cause', None)
    return cause if isinstance(cause, BaseException) else exc
