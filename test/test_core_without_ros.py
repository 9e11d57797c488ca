"""graspq_core imports, and its tests run, in an environment with no ROS at all."""

import os
import pkgutil
import subprocess

from conftest import ROOT

WITHOUT_ROS = os.path.join(ROOT, 'tools', 'without_ros.sh')
PYTHON = os.path.join(ROOT, '.venv', 'bin', 'python')

IMPORT_ALL = r'''
import importlib, os, pkgutil, sys
import noros
import graspq_core
assert 'AMENT_PREFIX_PATH' not in os.environ and 'ROS_DISTRO' not in os.environ
names = [m.name for m in pkgutil.walk_packages(graspq_core.__path__, 'graspq_core.')]
for name in names:
    importlib.import_module(name)
loaded = [m for m in sys.modules if m.split('.')[0] in noros.ROS_MODULES]
assert not loaded, loaded
try:
    import rclpy  # noqa
except ImportError:
    print('rclpy blocked')
print(len(names), 'modules')
'''


def test_every_core_module_imports_without_ros():
    out = subprocess.run([WITHOUT_ROS, PYTHON, '-c', IMPORT_ALL], capture_output=True,
                         text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert 'rclpy blocked' in out.stdout
    import graspq_core
    expected = len(list(pkgutil.walk_packages(graspq_core.__path__, 'graspq_core.')))
    assert f'{expected} modules' in out.stdout


def test_core_tests_run_without_ros():
    """A sample of the core's own tests, run under the blocker (make test runs all of them)."""
    sample = os.path.join(ROOT, 'graspq_core', 'tests', 'test_tracking.py')
    out = subprocess.run([WITHOUT_ROS, PYTHON, '-m', 'pytest', '-p', 'noros', '-q', sample],
                         capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert out.returncode == 0, out.stdout + out.stderr
    assert ' passed' in out.stdout
