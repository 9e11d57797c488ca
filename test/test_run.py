"""`graspq run` resolves executables exactly as ros2run: ament index, then <prefix>/lib/<pkg>."""

import os
import stat
import subprocess
import sys

import pytest

from conftest import graspq_exe, wait_for

from graspq_core.cli.run import executable_paths, find_executable, package_prefix
from graspq_core.errors import InputError, UnknownNameError


def _fake_prefix(root, package, executables):
    marker = root / 'share' / 'ament_index' / 'resource_index' / 'packages'
    marker.mkdir(parents=True)
    (marker / package).write_text('')
    lib = root / 'lib' / package
    lib.mkdir(parents=True)
    for name, mode in executables.items():
        path = lib / name
        path.write_text('#!/bin/sh\necho run-' + name + ' "$@"\n')
        path.chmod(mode)
    return str(root)


def test_resolution_follows_the_ament_index(tmp_path):
    first = _fake_prefix(tmp_path / 'a', 'demo_pkg', {'tool': 0o755, 'data.txt': 0o644})
    second = _fake_prefix(tmp_path / 'b', 'demo_pkg', {'other': 0o755})
    search = os.pathsep.join([str(tmp_path / 'empty'), first, second])
    assert package_prefix('demo_pkg', search) == first  # first prefix with the resource wins
    assert [os.path.basename(p) for p in executable_paths('demo_pkg', search)] == ['tool']
    assert find_executable('demo_pkg', 'tool', search).endswith('/a/lib/demo_pkg/tool')
    with pytest.raises(UnknownNameError, match="no executable 'other'"):
        find_executable('demo_pkg', 'other', search)
    with pytest.raises(UnknownNameError, match='not found in the ament index'):
        package_prefix('missing_pkg', search)
    with pytest.raises(InputError, match='AMENT_PREFIX_PATH is not set'):
        package_prefix('demo_pkg', '')
    with pytest.raises(InputError, match='not a valid package name'):
        package_prefix('Bad-Name', search)


def test_dot_folders_are_skipped(tmp_path):
    prefix = _fake_prefix(tmp_path / 'a', 'demo_pkg', {})
    hidden = tmp_path / 'a' / 'lib' / 'demo_pkg' / '.hidden'
    hidden.mkdir()
    (hidden / 'tool').write_text('')
    (hidden / 'tool').chmod(stat.S_IRWXU)
    assert executable_paths('demo_pkg', prefix) == []


def test_cli_runs_an_executable_with_arguments(tmp_path):
    prefix = _fake_prefix(tmp_path / 'a', 'demo_pkg', {'tool': 0o755})
    env = dict(os.environ, AMENT_PREFIX_PATH=prefix)
    out = subprocess.run([graspq_exe(), 'run', 'demo_pkg', 'tool', '--ros-args', '-p', 'x:=1'],
                         capture_output=True, text=True, env=env, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == 'run-tool --ros-args -p x:=1'
    missing = subprocess.run([graspq_exe(), 'run', 'demo_pkg', 'nope'], capture_output=True,
                             text=True, env=env, timeout=60)
    assert missing.returncode == 2
    assert missing.stderr.strip() == ("graspq run: error: no executable 'nope' found in package "
                                      "'demo_pkg'")


@pytest.mark.ros
def test_installed_node_runs_through_graspq_run(spawn, ros_env):
    """The installed object_tracker is found via the ament index and publishes poses."""
    rclpy = pytest.importorskip('rclpy')
    from geometry_msgs.msg import PoseStamped
    from graspq_nodes.qos import POSE

    path = find_executable('graspq_nodes', 'object_tracker')
    assert path.endswith(os.path.join('install', 'graspq_nodes', 'lib', 'graspq_nodes',
                                      'object_tracker'))
    proc = spawn([graspq_exe(), 'run', 'graspq_nodes', 'object_tracker', '--ros-args',
                  '-r', '__ns:=/run_test', '-p', 'rate_hz:=20.0', '-p', 'frame_id:=base_link',
                  '-p', "ground_truth_topic:=''"], 'tracker')
    rclpy.init()
    try:
        node = rclpy.create_node('tracker_probe')
        received = []
        node.create_subscription(PoseStamped, '/run_test/object_pose', received.append, POSE)

        def spin_until_three():
            rclpy.spin_once(node, timeout_sec=0.1)
            return len(received) >= 3

        assert wait_for(spin_until_three, 30), proc.output()
        assert received[0].header.frame_id == 'base_link'
        assert abs(received[0].pose.position.x - 0.5) < 0.05  # static pose + mm noise
        assert received[0].pose.position.x != received[1].pose.position.x  # noisy
        node.destroy_node()
    finally:
        rclpy.try_shutdown()
    assert proc.stop() == 0, proc.output()  # Ctrl-C shuts down cleanly
    assert sys.executable
