"""Shared fixtures for the end-to-end tests (real rclpy, nodes in separate processes).

``suite`` is one ``graspq up`` for the whole session (the suite, corpus and concurrency tests
share it); its client node lives in a context of its own, so tests that init and shut down the
default rclpy context do not disturb it.
"""

import os
import random
import shutil
import signal
import subprocess
import sys
import threading
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _ros_ready():
    return (bool(os.environ.get('AMENT_PREFIX_PATH'))
            and os.path.isdir(os.path.join(ROOT, 'install')))


@pytest.fixture(scope='session', autouse=True)
def ros_domain():
    """A private ROS domain per test session, so parallel runs on one machine do not meet."""
    os.environ.setdefault('ROS_DOMAIN_ID', str(random.Random(os.getpid()).randint(1, 100)))
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    return int(os.environ['ROS_DOMAIN_ID'])


def _uses_suite(module, session):
    return any('suite' in getattr(item, 'fixturenames', ()) for item in session.items
               if getattr(item, 'module', None) is module)


@pytest.fixture(scope='module', autouse=True)
def module_domain(request, ros_domain):
    """The ROS domain of a module's nodes and clients: the suite's for a module that uses the
    suite, else a second one of the session's own.

    The suite stays up from the first module that needs it to the end of the session, and it
    publishes /tf, /joint_states and /graspq/*: a module that starts its own tracker, sim_driver
    or executor under those names would read the suite's messages as its own, and the suite's
    tracker would follow that module's ground truth (in a shuffled run: an arm that did not
    follow its trajectory, a hand 2 m off its forward kinematics)."""
    if _uses_suite(request.module, request.session):
        yield ros_domain
        return
    own = ros_domain % 101 + 1   # 1-101: domains whose ports stay below the ephemeral range
    os.environ['ROS_DOMAIN_ID'] = str(own)
    try:
        yield own
    finally:
        os.environ['ROS_DOMAIN_ID'] = str(ros_domain)


@pytest.fixture(scope='module')
def ros_env(module_domain):
    """The environment for a module's ROS processes (its ROS domain included)."""
    _require_ros()
    return dict(os.environ)


def _require_ros():
    if not _ros_ready():
        pytest.skip('ROS environment not sourced (source env.sh)')


class Process:
    """A child process whose output goes to a file, stopped with SIGINT like Ctrl-C."""

    def __init__(self, argv, log_path, env=None):
        self.log_path = log_path
        self._log = open(log_path, 'wb')
        from graspq_core.cli.up import _die_with_parent
        # SIGTERM when the test process dies, however: no suite outlives a killed test run
        self.proc = subprocess.Popen(argv, stdout=self._log, stderr=subprocess.STDOUT, env=env,
                                     start_new_session=True,
                                     preexec_fn=_die_with_parent(os.getpid()))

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


OBJECT, HAND = 'bottle', 'barrett'  # upright: reachable top and side grasps


class Client:
    """An rclpy node in its own context, spun by an executor in a thread.

    ``single_threaded``: for high-rate topics (joint states at 120 Hz): rclpy's
    MultiThreadedExecutor received only a quarter of 2 x 120 messages/s here, with gaps of
    0.7 s; a SingleThreadedExecutor gets every one.
    """

    def __init__(self, name, single_threaded=False, domain_id=None):
        import rclpy
        from rclpy.executors import MultiThreadedExecutor, SingleThreadedExecutor
        self.context = rclpy.Context()
        self.context.init(domain_id=domain_id)
        self.node = rclpy.create_node(name, context=self.context)
        kind = SingleThreadedExecutor if single_threaded else MultiThreadedExecutor
        self.executor = kind(context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()
        self.context.try_shutdown()


class ActionCaller:
    """An action client spun only by the thread that calls it.

    rclpy's ActionClient (Jazzy) loses a goal response that arrives before send_goal_async has
    registered the goal, which happens when an executor spins it in another thread
    (ros2/rclpy#1123: "Ignoring unexpected goal response", a future that never completes); here
    sending and spinning happen in one thread.
    """

    def __init__(self, action_type, name, domain_id=None):
        import rclpy
        from rclpy.action import ActionClient
        from rclpy.executors import SingleThreadedExecutor
        self.context = rclpy.Context()
        self.context.init(domain_id=domain_id)
        self.node = rclpy.create_node('action_caller', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.client = ActionClient(self.node, action_type, name)

    def until(self, predicate, timeout):
        """Spin until ``predicate()`` is true (True) or ``timeout`` s pass (False)."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if predicate():
                return True
            self.executor.spin_once(timeout_sec=0.05)
        return bool(predicate())

    def wait_for_server(self, timeout, settle=1.0):
        """Wait for the server, then ``settle`` s more: the server is 'ready' once this client
        sees its services, which may be before the server has matched this client's response
        readers, and rmw_fastrtps drops a response whose reader is not matched within 100 ms
        (a first goal sent at once got no goal response under load)."""
        if not self.until(self.client.server_is_ready, timeout):
            return False
        self.until(lambda: False, settle)
        return True

    def send(self, goal, feedback=None, timeout=30):
        """The goal handle (accepted or not) of a goal, or None when no answer came."""
        future = self.client.send_goal_async(
            goal, feedback_callback=(lambda f: feedback.append(f.feedback))
            if feedback is not None else None)
        return future.result() if self.until(future.done, timeout) else None

    def close(self):
        self.client.destroy()
        self.executor.shutdown()
        self.node.destroy_node()
        self.context.try_shutdown()


@pytest.fixture(scope='session')
def test_model(tmp_path_factory):
    """A small, quickly trained model (synthetic campaign) so the suite does not depend on the
    shipped model's training."""
    from graspq_core.learning.synthetic import write_synthetic_campaign
    root = tmp_path_factory.mktemp('model')
    write_synthetic_campaign(str(root / 'data'))
    out = subprocess.run([graspq_exe(), 'train', '--data', str(root / 'data'), '--out',
                          str(root / 'model'), '--classifier', 'logreg', '--grid', 'none',
                          '--folds', '3', '--json'], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    return str(root / 'model')


@pytest.fixture(scope='session')
def suite(tmp_path_factory, test_model, ros_domain):
    """The six nodes under `graspq up` in /graspq, with the test model; the data folders are the
    model's folder and the suite's own tmp folder (``tmp``, where tests put hands and models)."""
    _require_ros()
    pytest.importorskip('rclpy')
    from geometry_msgs.msg import PoseStamped
    from graspq_msgs.action import ExecuteGrasp
    from graspq_msgs.srv import RankGrasps
    tmp = tmp_path_factory.mktemp('suite')
    (tmp / 'data').mkdir()
    bag_dir = str(tmp / 'bags')
    argv = [graspq_exe(), 'up', '--log-dir', str(tmp / 'logs'),
            '--data-dir', os.path.dirname(test_model), '--data-dir', str(tmp / 'data'),
            '-p', f'success_predictor:model:={test_model}',
            '-p', f'grasp_executor:bag_dir:={bag_dir}', '-p', f'grasp_executor:object_id:={OBJECT}',
            '-p', f'grasp_executor:hand:={HAND}', '-p', 'candidate_generator:max_candidates:=40',
            '-p', 'object_tracker:rate_hz:=20.0']
    # the suite's domain whichever module asks for it first
    proc = Process(argv, str(tmp / 'up.log'), env=dict(os.environ, ROS_DOMAIN_ID=str(ros_domain)))
    client = Client('suite_test_client', domain_id=ros_domain)
    info = {}
    try:
        node = client.node
        info.update({'node': node, 'tmp': tmp, 'data': tmp / 'data', 'bag_dir': bag_dir,
                     'proc': proc, 'model': test_model, 'logs': tmp / 'logs'})
        from graspq_msgs.srv import EvaluateGrasps, GenerateCandidates, PredictGrasps
        for srv, name in ((RankGrasps, 'rank_grasps'),
                          (GenerateCandidates, 'generate_candidates'),
                          (EvaluateGrasps, 'evaluate_grasps'), (PredictGrasps, 'predict_grasps')):
            stage = node.create_client(srv, f'/graspq/{name}')
            assert stage.wait_for_service(timeout_sec=90), proc.output()
            node.destroy_client(stage)
        action = ActionCaller(ExecuteGrasp, '/graspq/execute_grasp', domain_id=ros_domain)
        info['action'] = action
        assert action.wait_for_server(90), proc.output()
        poses = []   # the ranker plans with the tracked pose: wait until the tracker publishes one
        sub = node.create_subscription(PoseStamped, '/graspq/object_pose', poses.append, 10)
        assert wait_for(lambda: poses, 30), proc.output()
        node.destroy_subscription(sub)
        time.sleep(0.2)   # the ranker's subscription gets it too
        yield info
    finally:
        try:
            client.close()
            if 'action' in info:
                info['action'].close()
        finally:
            code = proc.stop(30)
    assert code == 0, proc.output()
    log = proc.output()
    assert 'exited with' not in log, log


def call(node, srv_type, name, request, timeout=300.0):
    """Call a service and return its response (asserts it answers within ``timeout`` s)."""
    client = node.create_client(srv_type, name)
    assert client.wait_for_service(timeout_sec=30.0), f'{name} not available'
    future = client.call_async(request)
    assert wait_for(future.done, timeout, 0.02), f'{name} did not answer'
    node.destroy_client(client)
    return future.result()


def rank_request(**kw):
    from graspq_msgs.srv import RankGrasps
    req = RankGrasps.Request(object_id=kw.pop('object_id', OBJECT), hand=kw.pop('hand', HAND),
                             max_grasps=kw.pop('max_grasps', 5),
                             max_candidates=kw.pop('max_candidates', 40), seed=kw.pop('seed', 3))
    for k, v in kw.items():
        setattr(req, k, v)
    return req


def rank(node, **kw):
    from graspq_msgs.srv import RankGrasps
    return call(node, RankGrasps, '/graspq/rank_grasps', rank_request(**kw))


def world_pose(x=0.6, y=0.0, z=0.0, frame='world'):
    from geometry_msgs.msg import PoseStamped
    pose = PoseStamped()
    pose.header.frame_id = frame
    pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = x, y, z
    pose.pose.orientation.w = 1.0
    return pose


def resting_pose(object_id, x=0.5, y=0.0, table_height=0.30):
    """PoseStamped (world) of a built-in object in its most probable stable pose on the table
    at (x, y): a pose the ranker can plan for (a world_pose() at z = 0 is inside the table)."""
    from graspq_core.objects import load_object
    from graspq_core.types import Pose
    from graspq_nodes.conversions import pose_to_msg
    m = load_object(object_id).stable_poses()[0][0].copy()
    m[0, 3], m[1, 3] = x, y
    m[2, 3] += table_height
    return pose_to_msg(Pose.from_matrix(m, 'world'))


def execute(suite, goal, feedback=None, cancel_when=None, timeout=600):
    """Send a goal to the suite's executor; returns the result (status in suite['last_status'])."""
    action = suite['action']
    handle = action.send(goal, feedback, 30)
    assert handle is not None and handle.accepted
    if cancel_when is not None:
        assert action.until(cancel_when, 120), 'cancel condition never met'
        cancel = handle.cancel_goal_async()
        assert action.until(cancel.done, 30)
    result_future = handle.get_result_async()
    assert action.until(result_future.done, timeout)
    suite['last_status'] = result_future.result().status
    return result_future.result().result


def top_down_goal(min_tries=3, max_tries=3):
    """An ExecuteGrasp goal for a top-down grasp of OBJECT with HAND (feasible for the arm)."""
    from graspq_core.execution.handmade import top_down_candidate
    from graspq_core.simulation.world import World
    from graspq_core.objects import load_object
    from graspq_msgs.action import ExecuteGrasp
    from graspq_nodes.conversions import candidate_to_msg
    world = World.create(load_object(OBJECT, variant='light'), HAND)
    try:
        candidate = top_down_candidate(world, candidate_id='top-down-test')
    finally:
        world.close()
    return ExecuteGrasp.Goal(candidate=candidate_to_msg(candidate), variant='light',
                             min_tries=min_tries, max_tries=max_tries)
