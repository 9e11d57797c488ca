"""``main()`` shared by the nodes: init, spin, and a clean stop on SIGINT, SIGTERM or SIGHUP.

The executor spins in a thread; the main thread waits for a signal. On the first one the node
stops taking work (:meth:`GuardedNode.begin_stop`), running requests and goals stop at their next
check and answer their callers, and after at most ``STOP_TIMEOUT`` s the process exits: even a
callback stuck in a call that never returns cannot keep it alive (the exit does not wait for the
executor's worker threads). A second signal skips the wait.
"""

import os
import signal
import sys
import threading
import time

import rclpy
from rclpy.executors import (ExternalShutdownException, MultiThreadedExecutor,
                              SingleThreadedExecutor)
from rcl_interfaces.msg import ParameterDescriptor

from graspq_core.errors import GraspqError

#: Seconds a stopping node waits for its running callbacks to answer.
STOP_TIMEOUT = 5.0
#: Seconds given to the last answers to leave the process.
FLUSH = 0.3
SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


def run(node_factory, args=None, threads=None):
    """Create the node, spin it in a multi-threaded executor until a signal, stop it cleanly.

    Returns (and exits with) 0 after a signal or an external shutdown, 2 on a bad parameter at
    start-up (one line on stderr), 1 when the executor failed.
    """
    from rclpy.signals import SignalHandlerOptions
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    signals = []
    stop = threading.Event()

    def on_signal(signum, frame):
        signals.append(signum)
        stop.set()

    for s in SIGNALS:
        signal.signal(s, on_signal)
    node, status = None, 0
    try:
        node = node_factory()
    except GraspqError as exc:
        print(f'{node_factory.__name__}: error: {exc}', file=sys.stderr)
        status = 2
    except Exception as exc:  # noqa: BLE001 - a node that cannot start says why in one line
        print(f'{node_factory.__name__}: error: {type(exc).__name__}: {exc}'.splitlines()[0],
              file=sys.stderr)
        status = 1
    if node is not None:
        status = _spin_until_stopped(node, threads, stop, signals)
    try:
        if node is not None:
            node.close()
            node.destroy_node()
    except Exception as exc:  # noqa: BLE001
        print(f'{node_factory.__name__}: error while closing: {exc}', file=sys.stderr)
    rclpy.try_shutdown()
    sys.stdout.flush()
    sys.stderr.flush()
    # The executor's worker threads are not daemons; one blocked in a call that never returns
    # would keep the process alive. Everything is closed: leave now.
    os._exit(status)


def _spin_until_stopped(node, threads, stop, signals):
    # one thread: rclpy's SingleThreadedExecutor, which dispatches high-rate topics on time (its
    # multi-threaded one left 120 Hz commands and timers up to 1.8 s late here)
    executor = SingleThreadedExecutor() if threads == 1 else \
        MultiThreadedExecutor(num_threads=threads)
    executor.add_node(node)
    failure = []

    def spin():
        try:
            executor.spin()
        except (ExternalShutdownException, KeyboardInterrupt):
            pass
        except Exception as exc:  # noqa: BLE001
            if rclpy.ok(context=node.context):
                failure.append(exc)
        finally:
            stop.set()

    spinner = threading.Thread(target=spin, name='executor', daemon=True)
    spinner.start()
    while not stop.wait(0.2):
        pass
    stopper = getattr(node, 'begin_stop', None)
    if stopper is not None:
        stopper()
        end = time.monotonic() + STOP_TIMEOUT
        while time.monotonic() < end and len(signals) < 2 and not node.wait_idle(0.1):
            pass
        time.sleep(FLUSH)  # the last responses and results leave
    try:
        executor.shutdown(timeout_sec=1.0)
    except Exception:  # noqa: BLE001
        pass
    if failure:
        print(f'{node.get_name()}: error: executor failed: {failure[0]}', file=sys.stderr)
        return 1
    return 0


def declare(node, name, default, description, **kwargs):
    """Declare a parameter with a description and return its value."""
    node.declare_parameter(name, default, ParameterDescriptor(description=description, **kwargs))
    return node.get_parameter(name).value
