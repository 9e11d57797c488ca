"""``main()`` boilerplate shared by the nodes: init, spin, and a clean shutdown on Ctrl-C."""

import sys

import rclpy
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rcl_interfaces.msg import ParameterDescriptor

from graspq_core.errors import GraspqError


def run(node_factory, args=None, threads=None):
    """Create the node, spin it in a multi-threaded executor, destroy it and shut down."""
    rclpy.init(args=args)
    node = None
    try:
        node = node_factory()
        executor = MultiThreadedExecutor(num_threads=threads)
        executor.add_node(node)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # Ctrl-C can shut the context down while the executor builds its wait set; that is a
        # normal shutdown, anything else is a real error.
        if rclpy.ok():
            raise
    except GraspqError as exc:
        # A bad parameter at start-up: one line, non-zero exit.
        print(f'{node_factory.__name__}: error: {exc}', file=sys.stderr)
        return 2
    finally:
        if node is not None:
            close = getattr(node, 'close', None)
            if close:
                close()
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


def declare(node, name, default, description, **kwargs):
    """Declare a parameter with a description and return its value."""
    node.declare_parameter(name, default, ParameterDescriptor(description=description, **kwargs))
    return node.get_parameter(name).value
