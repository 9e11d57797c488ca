"""pytest plugin (``-p noros``) and helper: make every ROS module unimportable.

graspq_core must work with no ROS at all. The venv holds the ROS wheels, so the core tests run in
an environment without the ROS variables *and* with this import blocker, which fails any import
of a ROS package the way a machine without ROS would.
"""

import importlib.abc
import sys

ROS_MODULES = frozenset({
    'rclpy', 'rcl_interfaces', 'rosidl_runtime_py', 'rosidl_parser', 'rosidl_pycommon',
    'ament_index_python', 'builtin_interfaces', 'std_msgs', 'geometry_msgs', 'sensor_msgs',
    'visualization_msgs', 'action_msgs', 'tf2_msgs', 'graspq_msgs', 'graspq_nodes',
})


class _RosBlocker(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname, path=None, target=None):
        if fullname.split('.')[0] in ROS_MODULES:
            raise ModuleNotFoundError(f"No module named '{fullname}' (ROS is blocked here)")
        return None


def install():
    if not any(isinstance(f, _RosBlocker) for f in sys.meta_path):
        sys.meta_path.insert(0, _RosBlocker())


install()
