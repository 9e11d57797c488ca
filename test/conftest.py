"""Shared fixtures for the end-to-end tests (real rclpy, nodes in separate processes)."""

import os
import random
import shutil
import signal
import subprocess
import sys
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _ros_ready():
    return bool(os.environ.get('AMENT_PREFIX_PATH')) and os.path.isdir(os.path.join(ROOT, 'install'))


@pytest.fixture(scope='session', autouse=True)
def ros_domain():
    """A private ROS domain per test session, so parallel runs on one machine do not meet."""
    os.environ.setdefault('ROS_DOMAIN_ID', str(random.Random(os.getpid()).randint(1, 100)))
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    return int(os.environ['ROS_DOMAIN_ID'])


@pytest.fixture(scope='session')
def ros_env():
    if not _ros_ready():
        pytest.skip('ROS environment not sourced (source env.sh)')
    return dict(os.environ)


class Process:
    """A child process whose output goes to a file, stopped with SIGINT like Ctrl-C."""

    def __init__(self, argv, log_path, env=None):
        self.log_path = log_path
        self._log = open(log_path, 'wb')
        self.proc = subprocess.Popen(argv, stdout=self._log, stderr=subprocess.STDOUT, env=env,
                                     start_new_session=True)

    def output(self):
        with open(self.log_path, 'rb') as f:
            return f.read().decode(errors='replace')

    def stop(self, timeout=15.0):
        """SIGINT and wait; returns the exit code (kills the group after ``timeout``)."""
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGINT)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()
        if not self._log.closed:
            self._log.close()
        return self.proc.returncode


@pytest.fixture
def spawn(tmp_path, ros_env):
    """Start processes for a test; every one still running is stopped at its end."""
    started = []

    def _spawn(argv, name='proc', env=None):
        p = Process(argv, str(tmp_path / f'{name}-{len(started)}.log'), env=env or ros_env)
        started.append(p)
        return p

    yield _spawn
    for p in started:
        p.stop()


def wait_for(predicate, timeout=20.0, period=0.05):
    """Poll ``predicate`` until it is truthy; returns its value, or None on timeout."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(period)
    return None


def graspq_exe():
    """The ``graspq`` console script of this venv."""
    return shutil.which('graspq') or os.path.join(os.path.dirname(sys.executable), 'graspq')
