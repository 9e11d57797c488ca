"""What keeps a node serving whatever it is sent: guarded callbacks, bounded work, clean stops.

Every service, subscription, timer and action callback of a :class:`GuardedNode` runs inside a
guard: a :class:`graspq_core.errors.GraspqError` becomes ``success = false`` and its one-line
message; any other exception becomes ``success = false`` and a one-line "internal error" (with
paths removed), its traceback is logged at debug level, and the node keeps serving. A failed
request answers a fresh response (no half-filled fields).

Long work checks a :class:`Work` between its steps: it stops (``Cancelled``) when the node is
stopping, when the request's deadline (``request_timeout``) has passed, or when no client of the
service is left on the graph (the caller went away). ``begin_stop`` / ``wait_idle`` give the clean
stop of :func:`graspq_nodes.spin.run`: new requests are refused, running ones stop at their next
check and still answer.
"""

import contextlib
import re
import threading
import time
import traceback

from rclpy.node import Node

from graspq_core.errors import GraspqError
from graspq_nodes.spin import declare

#: Longest message put in a response.
MAX_MESSAGE = 300
_PATH = re.compile(r'(?<![\w.])(?:/[\w.@+-]+)+/?')


class Cancelled(GraspqError):
    """The work of a request was stopped: node stopping, deadline passed or caller gone."""


def one_line(exc):
    """The one-line message a caller gets for an exception.

    A GraspqError says what was wrong with the request; anything else is an internal error,
    reported by type with absolute paths removed (a reply reveals nothing about the file system).
    """
    if isinstance(exc, GraspqError):
        text = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    else:
        detail = str(exc).strip().splitlines()[0] if str(exc).strip() else ''
        detail = _PATH.sub('<path>', detail)
        text = f'internal error ({type(exc).__name__}{": " + detail if detail else ""}); ' \
               'the node keeps serving'
    return text if len(text) <= MAX_MESSAGE else text[:MAX_MESSAGE - 3] + '...'


class Work:
    """The bounds of one request's work; call :meth:`check` between steps."""

    #: Seconds between two looks at the graph for the caller.
    POLL = 0.5

    def __init__(self, node, timeout, service=None):
        self.node = node
        self.timeout = float(timeout)
        self.started = time.monotonic()
        self.deadline = self.started + self.timeout
        self.service = service
        self._polled = self.started

    def remaining(self):
        return self.deadline - time.monotonic()

    def stopped(self):
        """The reason the work must stop, or None."""
        if self.node.stopping.is_set():
            return 'stopped: the node is shutting down'
        now = time.monotonic()
        if now > self.deadline:
            return f'stopped after {self.timeout:g} s (request_timeout of {self.node.get_name()})'
        if self.service is not None and now - self._polled >= self.POLL:
            self._polled = now
            try:
                gone = self.node.count_clients(self.service) == 0
            except Exception:  # noqa: BLE001 - the graph cannot be read while the node shuts down
                gone = False
            if gone:
                return 'stopped: the caller went away'
        return None

    def check(self):
        """Raise :class:`Cancelled` when the work must stop."""
        reason = self.stopped()
        if reason:
            raise Cancelled(reason)


class GuardedNode(Node):
    """A Node whose callbacks are guarded and whose work is bounded and stoppable.

    Parameters are read-only at run time unless named in :attr:`WRITABLE_PARAMETERS`: graspq's
    own are declared read-only, and this also holds for the ones rclpy declares for every node
    (``use_sim_time``: switching it on at run time would stop the node's clock until a /clock
    arrives, and stamp its poses 0). They are set at start (``-p use_sim_time:=true``).
    """

    #: parameters a peer may change at run time (each node checks their values itself)
    WRITABLE_PARAMETERS: frozenset = frozenset()

    def __init__(self, name, **kwargs):
        super().__init__(name, **kwargs)
        self.add_on_set_parameters_callback(self._refuse_read_only)
        self.stopping = threading.Event()
        self._busy = 0
        self._idle = threading.Condition()
        self.request_timeout = declare(
            self, 'request_timeout', 120.0,
            's a request may work before it is stopped and answered with an error', read_only=True)
        if not 0 < self.request_timeout <= 3600:
            from graspq_core.errors import InputError
            raise InputError('request_timeout must be in (0, 3600] s')

    def _refuse_read_only(self, params):
        from rcl_interfaces.msg import SetParametersResult
        # a parameter being declared is not declared yet: only changes of declared ones count
        fixed = [p.name for p in params
                 if self.has_parameter(p.name) and p.name not in self.WRITABLE_PARAMETERS]
        if fixed:
            return SetParametersResult(successful=False, reason=(
                f'parameter {fixed[0]} is read-only at run time (set it at start: '
                f'-p {fixed[0]}:=VALUE)'))
        return SetParametersResult(successful=True)

    # --- stopping -------------------------------------------------------------------------------
    def begin_stop(self):
        """Refuse new work; running work stops at its next :meth:`Work.check`."""
        self.stopping.set()

    def wait_idle(self, timeout):
        """Wait until no callback runs (True) or ``timeout`` s have passed (False)."""
        end = time.monotonic() + timeout
        with self._idle:
            while self._busy:
                left = end - time.monotonic()
                if left <= 0:
                    return False
                self._idle.wait(left)
        return True

    @contextlib.contextmanager
    def busy(self):
        with self._idle:
            self._busy += 1
        try:
            yield
        finally:
            with self._idle:
                self._busy -= 1
                self._idle.notify_all()

    # --- guarded callbacks ----------------------------------------------------------------------
    def report(self, where, exc):
        """Log a failed callback: one line (warning for internal errors), traceback at debug."""
        message = one_line(exc)
        if isinstance(exc, Cancelled):
            self.get_logger().info(f'{where}: {message}')
        elif isinstance(exc, GraspqError):
            self.get_logger().debug(f'{where}: {message}')
        else:
            self.get_logger().warning(f'{where}: {message}')
            self.get_logger().debug(f'{where}: ' + traceback.format_exc())
        return message

    def guarded_service(self, srv_type, name, handler, callback_group=None, timeout=None):
        """create_service whose ``handler(request, response, work)`` is guarded.

        The handler fills ``response`` (success and message included) and returns it; whatever it
        raises is answered as ``success = false``.
        """
        holder = {}

        def callback(request, response):
            if self.stopping.is_set():
                return self._failed(srv_type, 'refused: the node is shutting down')
            with self.busy():
                work = Work(self, timeout or self.request_timeout, holder['service'].srv_name)
                try:
                    return handler(request, response, work)
                except Exception as exc:  # noqa: BLE001 - the whole point of the guard
                    return self._failed(srv_type, self.report(name, exc))

        holder['service'] = self.create_service(srv_type, name, callback,
                                                callback_group=callback_group)
        return holder['service']

    @staticmethod
    def _failed(srv_type, message):
        response = srv_type.Response()
        response.success = False
        response.message = message
        return response

    def guarded(self, where, func):
        """A subscription / timer callback that logs instead of raising and skips when stopping."""
        def callback(*args):
            if self.stopping.is_set():
                return None
            with self.busy():
                try:
                    return func(*args)
                except Exception as exc:  # noqa: BLE001
                    self.report(where, exc)
                    return None
        return callback

    def guarded_subscription(self, msg_type, topic, func, qos, callback_group=None):
        return self.create_subscription(msg_type, topic, self.guarded(topic, func), qos,
                                        callback_group=callback_group)

    def guarded_timer(self, period, func, callback_group=None):
        return self.create_timer(period, self.guarded('timer', func),
                                 callback_group=callback_group)

    def close(self):
        """Release what the node holds (files, simulations); called once at exit."""
