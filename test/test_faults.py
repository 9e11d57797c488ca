"""Faults: a stage that is abandoned, stalls or dies; nodes that die; signals to the suite.

Each suite here runs in a namespace of its own beside the session's suite in /graspq, which is
also the test that two suites share one graph (`graspq up --namespace`).
"""

import os
import signal
import sys
import textwrap
import time

import pytest

from conftest import call, Client, graspq_exe, Process, resting_pose, wait_for, world_pose

pytestmark = pytest.mark.ros
NS = '/other'


def _pid(log, node):
    """The pid `graspq up` printed for ``node`` (the latest start)."""
    import re
    found = re.findall(rf'{node} \(pid (\d+)\)', log)
    return int(found[-1]) if found else None


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:  # a zombie is not alive
        with open(f'/proc/{pid}/stat') as f:
            return f.read().split(')')[-1].split()[0] != 'Z'
    except OSError:
        return False
    return True


def _cpu_seconds(pid):
    """CPU seconds (user + system) a process has used so far."""
    with open(f'/proc/{pid}/stat') as f:
        fields = f.read().split(')')[-1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def _children(pid):
    """Pids of the direct children of ``pid``."""
    try:
        with open(f'/proc/{pid}/task/{pid}/children') as f:
            return [int(p) for p in f.read().split()]
    except OSError:
        return []


@pytest.fixture(scope='module')
def other(suite, tmp_path_factory):
    """A second suite (no tracker, no executor) in /other, beside the session's /graspq."""
    tmp = tmp_path_factory.mktemp('other')
    proc = Process([graspq_exe(), 'up', '--namespace', NS, '--log-dir', str(tmp / 'logs'),
                    '--nodes', 'candidate_generator,metric_evaluator,success_predictor,'
                    'grasp_ranker', '--max-restarts', '2',
                    '-p', 'candidate_generator:max_candidates:=7',
                    '-p', 'grasp_ranker:stage_timeout:=8.0',
                    # every candidate goes to the evaluator in one request, as the faults below
                    # need: with the arm's checks first, a request reaches it in chunks, and one
                    # killed between two chunks was restarted in time to serve the next
                    '-p', 'grasp_ranker:reachable_only:=false'], str(tmp / 'up.log'))
    client = Client('faults_client')
    try:
        from graspq_msgs.srv import RankGrasps
        ranker = client.node.create_client(RankGrasps, f'{NS}/rank_grasps')
        assert ranker.wait_for_service(timeout_sec=90), proc.output()
        # the first closures of a cold suite load meshes and hands: warm it before timing
        assert wait_for(lambda: _rank(client.node).success, 90, period=1.0), proc.output()
        yield {'proc': proc, 'node': client.node, 'logs': tmp / 'logs', 'tmp': tmp}
    finally:
        try:
            client.close()
        finally:
            proc.stop(30)


def _rank(node, **kw):
    from graspq_msgs.srv import RankGrasps
    req = RankGrasps.Request(object_id='bottle', hand='barrett', max_grasps=3,
                             max_candidates=kw.pop('max_candidates', 10), seed=kw.pop('seed', 1),
                             object_pose=resting_pose('bottle'))
    return call(node, RankGrasps, f'{NS}/rank_grasps', req, timeout=kw.pop('timeout', 120))


def _rank_async(node, **kw):
    from graspq_msgs.srv import RankGrasps
    client = node.create_client(RankGrasps, f'{NS}/rank_grasps')
    assert client.wait_for_service(timeout_sec=30)
    return client.call_async(RankGrasps.Request(
        object_id='bottle', hand='barrett', max_grasps=3, max_candidates=kw.get('n', 1500),
        seed=1, object_pose=resting_pose('bottle')))


def test_two_suites_share_one_graph(suite, other):
    from graspq_msgs.srv import GenerateCandidates
    wanted = {(node, ns) for ns in (NS, '/graspq')
              for node in ('candidate_generator', 'metric_evaluator', 'success_predictor',
                           'grasp_ranker')}
    assert wait_for(lambda: wanted <= set(other['node'].get_node_names_and_namespaces()), 30)
    req = GenerateCandidates.Request(object_id='box', hand='barrett', seed=0, quiet=True)
    assert call(other['node'], GenerateCandidates, f'{NS}/generate_candidates',
                req).n_generated == 7
    assert call(suite['node'], GenerateCandidates, '/graspq/generate_candidates',
                req).n_generated == 40
    # the /other ranker calls the /other stages: their errors name them
    from graspq_msgs.srv import RankGrasps
    bad = call(other['node'], RankGrasps, f'{NS}/rank_grasps', RankGrasps.Request(
        object_id='box', hand='no_such_hand', max_grasps=1, object_pose=world_pose()))
    assert bad.message.startswith(f'{NS}/generate_candidates: unknown hand'), bad.message
    assert _rank(other['node']).success


CALLER = textwrap.dedent('''
    import sys, time, rclpy
    from graspq_msgs.srv import EvaluateGrasps, GenerateCandidates
    rclpy.init()
    node = rclpy.create_node('caller_that_leaves')
    gen = node.create_client(GenerateCandidates, sys.argv[1] + '/generate_candidates')
    gen.wait_for_service(timeout_sec=30)
    f = gen.call_async(GenerateCandidates.Request(object_id='bottle', hand='barrett',
                                                  max_candidates=1500, seed=2, quiet=True))
    rclpy.spin_until_future_complete(node, f, timeout_sec=60)
    ev = node.create_client(EvaluateGrasps, sys.argv[1] + '/evaluate_grasps')
    ev.wait_for_service(timeout_sec=30)
    ev.call_async(EvaluateGrasps.Request(object_id='bottle',
                                         candidates=f.result().candidates.candidates))
    rclpy.spin_once(node, timeout_sec=0.5)
    print('asked', flush=True)
    time.sleep(2.0)   # 1500 closures take 10 - 20 s here
    # leave without waiting for the answer: the client goes, then the process
    node.destroy_client(ev)
    node.destroy_node()
    rclpy.shutdown()
    print('left', flush=True)
''')


def test_a_request_without_a_pose_waits_for_the_first_tracked_one(other):
    """/other has no tracker: a request without a pose waits pose_wait_s (5 s) for one, then
    answers the error; one published while a request waits is the pose it ranks for."""
    from geometry_msgs.msg import PoseStamped
    from graspq_msgs.srv import RankGrasps
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    node = other['node']
    request = RankGrasps.Request(object_id='bottle', hand='barrett', max_grasps=3,
                                 max_candidates=10, seed=1)
    start = time.monotonic()
    r = call(node, RankGrasps, f'{NS}/rank_grasps', request, timeout=60)
    assert not r.success and 'pose_wait_s' in r.message and 'object_pose' in r.message
    assert time.monotonic() - start >= 4.5
    client = node.create_client(RankGrasps, f'{NS}/rank_grasps')
    pub = node.create_publisher(PoseStamped, f'{NS}/object_pose',
                                QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE))
    try:
        assert client.wait_for_service(timeout_sec=30)
        future = client.call_async(request)
        time.sleep(1.0)   # the request is waiting now
        # volatile: publish until the ranker's subscription has matched and answered
        pose = resting_pose('bottle')
        assert wait_for(lambda: pub.publish(pose) or future.done(), 60, period=0.2)
        assert future.result().success, future.result().message
    finally:
        node.destroy_publisher(pub)
        node.destroy_client(client)


def test_an_abandoned_request_stops_working(other, tmp_path):
    log = other['logs'] / 'metric_evaluator.log'
    script = tmp_path / 'caller.py'
    script.write_text(CALLER)
    caller = Process([sys.executable, str(script), NS], str(tmp_path / 'caller.log'))
    try:
        # the caller goes away by itself: stopped by SIGINT instead, the evaluator did not see it
        # leave within 20 s in two full `make test` runs (never in this module alone)
        assert wait_for(lambda: caller.proc.poll() is not None, 90), caller.output()
    finally:
        caller.stop()
    assert 'left' in caller.output(), caller.output()
    left = time.monotonic()
    assert wait_for(lambda: 'stopped: the caller went away' in log.read_text(), 20), \
        log.read_text()[-2000:]
    assert time.monotonic() - left < 10
    assert _rank(other['node']).success


def test_a_stalled_stage_is_a_timeout_error(other):
    pid = _pid(other['proc'].output(), 'metric_evaluator')
    os.kill(pid, signal.SIGSTOP)
    try:
        start = time.monotonic()
        answer = _rank(other['node'])
        elapsed = time.monotonic() - start
    finally:
        os.kill(pid, signal.SIGCONT)
    # alive but silent: a timeout that says the stage is still there (not that it went away)
    assert not answer.success and 'evaluate_grasps did not answer in 8 s (it is on the graph: ' \
        'stalled or busy)' in answer.message, answer.message
    assert elapsed < 20
    assert _rank(other['node']).success


def test_a_stage_that_dies_mid_request_is_an_error_and_is_restarted(other):
    node = other['node']
    pid = _pid(other['proc'].output(), 'metric_evaluator')
    before = _cpu_seconds(pid)
    future = _rank_async(node, n=1500)
    # killed while it closes: once it has spent a second of CPU on the request (a fixed sleep
    # killed it before the ranker, still generating on a loaded machine, had called it)
    assert wait_for(lambda: _cpu_seconds(pid) - before > 1.0, 60), 'the evaluator never started'
    os.kill(pid, signal.SIGKILL)
    killed = time.monotonic()
    assert wait_for(future.done, 30), 'the ranker never answered'
    answer = future.result()
    # DDS lists the killed server until its lease ends (about 20 s); the ranker sees the
    # restarted evaluator's new reply writer beside it and ends the call then, not at its
    # stage_timeout (8 s), saying the stage died, and drops the chunks queued behind it (2.5 s
    # measured; 18-23 s when the queued chunks were still sent one after another)
    answered = time.monotonic() - killed
    print(f'the ranker answered {answered:.1f} s after the SIGKILL: {answer.message}')
    assert not answer.success and 'evaluate_grasps was restarted while working on the ' \
        'request' in answer.message, answer.message
    assert answered < 15
    assert wait_for(lambda: 'metric_evaluator exited with -9; restarting it (1 of 2)'
                    in other['proc'].output(), 10), other['proc'].output()
    assert wait_for(lambda: _pid(other['proc'].output(), 'metric_evaluator') != pid, 10)
    assert wait_for(lambda: _rank(node, timeout=60).success, 60, period=1.0)
    assert other['proc'].proc.poll() is None


def test_restarts_are_bounded(ros_env, tmp_path):
    up = Process([graspq_exe(), 'up', '--namespace', '/restarts', '--nodes', 'object_tracker',
                  '--max-restarts', '1'], str(tmp_path / 'up.log'))
    try:
        assert wait_for(lambda: _children(up.proc.pid), 20)
        os.kill(_children(up.proc.pid)[0], signal.SIGKILL)
        assert wait_for(lambda: 'restarting it (1 of 1)' in up.output(), 10), up.output()
        assert wait_for(lambda: _children(up.proc.pid), 20)
        time.sleep(1.0)
        os.kill(_children(up.proc.pid)[0], signal.SIGKILL)
        assert wait_for(lambda: up.proc.poll() is not None, 20), up.output()
        assert up.proc.returncode == 1
        assert 'restarted 1 times already, stopping the suite' in up.output()
    finally:
        up.stop()


@pytest.mark.parametrize('how', ['SIGHUP', 'SIGTERM', 'SIGKILL'])
def test_no_node_outlives_graspq_up(ros_env, tmp_path, how):
    up = Process([graspq_exe(), 'up', '--namespace', f'/orphans_{how.lower()}', '--nodes',
                  'object_tracker,success_predictor'], str(tmp_path / 'up.log'))
    try:
        assert wait_for(lambda: len(_children(up.proc.pid)) == 2, 20), up.output()
        children = _children(up.proc.pid)
        time.sleep(3.0)  # the nodes are up and spinning
        os.kill(up.proc.pid, getattr(signal, how))
        start = time.monotonic()
        assert wait_for(lambda: not any(_alive(p) for p in children), 15), \
            f'{how}: nodes still running: {[p for p in children if _alive(p)]}'
        assert time.monotonic() - start < 15
        if how != 'SIGKILL':
            assert wait_for(lambda: up.proc.poll() is not None, 15)
            assert 'stopped object_tracker=0, success_predictor=0' in up.output(), up.output()
    finally:
        up.stop()


def test_sigint_during_a_goal_aborts_it_with_its_tries_and_stops_every_node(tmp_path):
    from conftest import top_down_goal
    from graspq_msgs.action import ExecuteGrasp
    from conftest import ActionCaller
    ns = '/stops'
    up = Process([graspq_exe(), 'up', '--namespace', ns, '--nodes',
                  'object_tracker,grasp_executor', '-p', 'grasp_executor:object_id:=box',
                  '-p', f'grasp_executor:bag_dir:={tmp_path / "bags"}',
                  '-p', 'object_tracker:rate_hz:=20.0'], str(tmp_path / 'up.log'))
    action = ActionCaller(ExecuteGrasp, f'{ns}/execute_grasp')
    try:
        assert action.wait_for_server(90), up.output()
        feedback = []
        handle = action.send(top_down_goal(5, 5), feedback)
        assert handle is not None and handle.accepted
        result_future = handle.get_result_async()
        assert action.until(lambda: any(f.try_index >= 1 for f in feedback), 120), up.output()
        os.killpg(up.proc.pid, signal.SIGINT)
        stopped = time.monotonic()
        assert action.until(result_future.done, 15), 'the client never got a result'
        result = result_future.result()
        assert result.status == 6  # ABORTED
        assert 'shutting down' in result.result.message and 1 <= len(result.result.tries) < 5
        assert wait_for(lambda: up.proc.poll() is not None, 20), up.output()
        assert time.monotonic() - stopped < 20
        assert 'stopped object_tracker=0, grasp_executor=0' in up.output(), up.output()
    finally:
        action.close()
        up.stop()
