"""The node suite end to end: real rclpy, each node in its own process (`graspq up`).

Covers "rank grasps for object", the ExecuteGrasp action (feedback, bag, cancel), bag replay into
the evaluator, offline relabelling, model reload, and every bad request the README names.
"""

import hashlib
import math
import os
import subprocess
import sys
import threading
import time

import pytest

from conftest import graspq_exe, Process, ROOT, wait_for

rclpy = pytest.importorskip('rclpy')
from geometry_msgs.msg import PoseStamped  # noqa: E402
from graspq_msgs.action import ExecuteGrasp  # noqa: E402
from graspq_msgs.msg import ExperimentalGrasp, GraspClass, ProtocolStep  # noqa: E402
from graspq_msgs.srv import (EvaluateGrasps, GenerateCandidates, PredictGrasps,  # noqa: E402
                             RankGrasps)
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue  # noqa: E402
from rcl_interfaces.srv import SetParameters  # noqa: E402
from rclpy.action import ActionClient  # noqa: E402
from rclpy.executors import MultiThreadedExecutor  # noqa: E402
from visualization_msgs.msg import Marker, MarkerArray  # noqa: E402

pytestmark = pytest.mark.ros
OBJECT, HAND = 'bottle', 'barrett'  # upright: reachable top and side grasps


@pytest.fixture(scope='module')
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


@pytest.fixture(scope='module')
def suite(tmp_path_factory, test_model):
    tmp = tmp_path_factory.mktemp('suite')
    env = dict(os.environ)
    bag_dir = str(tmp / 'bags')
    argv = [graspq_exe(), 'up', '--log-dir', str(tmp / 'logs'),
            '--data-dir', os.path.dirname(test_model), '--data-dir', str(tmp),
            '-p', f'success_predictor:model:={test_model}',
            '-p', f'grasp_executor:bag_dir:={bag_dir}', '-p', f'grasp_executor:object_id:={OBJECT}',
            '-p', f'grasp_executor:hand:={HAND}', '-p', 'candidate_generator:max_candidates:=40',
            '-p', 'object_tracker:rate_hz:=20.0']
    proc = Process(argv, str(tmp / 'up.log'), env=env)
    rclpy.init()
    node = rclpy.create_node('suite_test_client')
    executor = MultiThreadedExecutor()
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    info = {'node': node, 'tmp': tmp, 'bag_dir': bag_dir, 'proc': proc, 'model': test_model}
    client = node.create_client(RankGrasps, '/graspq/rank_grasps')
    assert client.wait_for_service(timeout_sec=90), proc.output()
    action = ActionClient(node, ExecuteGrasp, '/graspq/execute_grasp')
    assert action.wait_for_server(timeout_sec=90), proc.output()
    info['action'] = action
    poses = []   # the ranker plans with the tracked pose: wait until the tracker publishes one
    sub = node.create_subscription(PoseStamped, '/graspq/object_pose', poses.append, 10)
    assert wait_for(lambda: poses, 30), proc.output()
    node.destroy_subscription(sub)
    time.sleep(0.2)   # the ranker's subscription gets it too
    yield info
    executor.shutdown()
    node.destroy_node()
    rclpy.try_shutdown()
    assert proc.stop(30) == 0, proc.output()
    log = proc.output()
    assert 'exited with' not in log, log


def call(node, srv_type, name, request, timeout=300.0):
    client = node.create_client(srv_type, name)
    assert client.wait_for_service(timeout_sec=30.0), f'{name} not available'
    future = client.call_async(request)
    assert wait_for(future.done, timeout, 0.02), f'{name} did not answer'
    node.destroy_client(client)
    return future.result()


def rank(node, **kw):
    req = RankGrasps.Request(object_id=kw.pop('object_id', OBJECT), hand=kw.pop('hand', HAND),
                             max_grasps=kw.pop('max_grasps', 5),
                             max_candidates=kw.pop('max_candidates', 40), seed=kw.pop('seed', 3))
    for k, v in kw.items():
        setattr(req, k, v)
    return call(node, RankGrasps, '/graspq/rank_grasps', req)


def test_rank_grasps_order_fields_and_markers(suite):
    node = suite['node']
    markers = []
    sub = node.create_subscription(MarkerArray, '/graspq/ranked_grasps/markers', markers.append, 10)
    time.sleep(0.5)
    r = rank(node, max_grasps=5)
    assert r.success, r.message
    assert r.n_candidates > 0 and 0 < r.n_evaluated <= r.n_candidates
    assert 1 <= len(r.grasps) <= 5
    assert [g.rank for g in r.grasps] == list(range(1, len(r.grasps) + 1))
    p = [g.prediction.success_probability for g in r.grasps]
    assert p == sorted(p, reverse=True) and all(0.0 <= v <= 1.0 for v in p)
    for g in r.grasps:
        assert g.hand_pose.header.frame_id == 'world'
        assert g.evaluation.candidate.hand_pose.header.frame_id == 'object'
        assert g.evaluation.candidate.object_id == OBJECT and g.evaluation.candidate.hand == HAND
        assert g.evaluation.closure_status == 0 and g.evaluation.contacts
        assert math.isfinite(g.evaluation.metrics.qa1)
        assert g.prediction.candidate_id == g.evaluation.candidate.id and g.prediction.model_id
        assert math.isclose(g.prediction.p_robust + g.prediction.p_fragile
                            + g.prediction.p_futile, 1.0, abs_tol=1e-6)
        assert g.hand_pose.pose.position.z > 0.25  # above the table the object rests on
    assert len({g.evaluation.candidate.id for g in r.grasps}) == len(r.grasps)
    assert wait_for(lambda: markers, 10)
    m = markers[-1].markers
    assert m[0].action == Marker.DELETEALL
    assert len(m) == 1 + 3 * len(r.grasps)
    assert {x.header.frame_id for x in m} == {'world'}
    node.destroy_subscription(sub)


def _resting_pose_msg():
    from graspq_core.objects import load_object
    from graspq_core.simulation.world import World
    from graspq_core.types import Pose
    from graspq_nodes.conversions import pose_to_msg
    world = World.create(load_object(OBJECT, variant='light'), HAND, arm=False)
    try:
        return pose_to_msg(Pose.from_matrix(world.resting_pose(0), 'world'))
    finally:
        world.close()


def test_concurrent_rank_calls_are_answered_correctly(suite):
    node = suite['node']
    pose = _resting_pose_msg()   # one pose for all: the tracked one is noisy
    requests = [dict(seed=11, max_grasps=6, object_pose=pose),
                dict(seed=12, max_grasps=6, object_pose=pose),
                dict(seed=11, max_grasps=6, hand='sdh', object_pose=pose)]
    serial = [rank(node, **dict(r)) for r in requests]
    results = [None] * len(requests)

    def worker(i):
        results[i] = rank(node, **dict(requests[i]))

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(len(requests))]
    for t in threads:
        t.start()
    for t in threads:
        t.join(300)
    # pybullet contact caching makes a closure depend slightly on what was closed before it in
    # the same client, so near-equal probabilities may swap; a race (answers mixed between
    # requests) would show as other candidates, other hands or other counts.
    for i, r in enumerate(results):
        assert r is not None and r.success, r and r.message
        assert r.n_candidates == serial[i].n_candidates
        assert abs(r.n_evaluated - serial[i].n_evaluated) <= 1
        ids = {g.evaluation.candidate.id for g in r.grasps}
        expected = {g.evaluation.candidate.id for g in serial[i].grasps}
        assert len(ids & expected) >= len(expected) // 2
        p = [g.prediction.success_probability for g in r.grasps]
        assert p == sorted(p, reverse=True)
    assert all(g.evaluation.candidate.hand == 'sdh' for g in results[2].grasps)
    assert not ({g.evaluation.candidate.id for g in results[0].grasps}
                & {g.evaluation.candidate.id for g in results[1].grasps})  # other seeds


def test_bad_requests_get_clear_answers_and_the_nodes_keep_serving(suite):
    node = suite['node']
    bad = rank(node, object_id='no_such_object')
    assert not bad.success and 'no_such_object' in bad.message
    bad = rank(node, hand='no_such_hand')
    assert not bad.success and 'no_such_hand' in bad.message
    bad = rank(node, max_grasps=0)
    assert not bad.success and 'max_grasps' in bad.message
    pose = PoseStamped()
    pose.header.frame_id = 'world'
    pose.pose.position.x = float('nan')
    pose.pose.orientation.w = 1.0
    bad = rank(node, object_pose=pose)
    assert not bad.success and 'NaN' in bad.message
    pose.pose.position.x, pose.pose.orientation.w = 0.5, 3.0
    bad = rank(node, object_pose=pose)
    assert not bad.success and 'normalised' in bad.message
    ev = call(node, EvaluateGrasps, '/graspq/evaluate_grasps', EvaluateGrasps.Request(
        object_id=OBJECT))
    assert not ev.success and 'no candidates' in ev.message
    pr = call(node, PredictGrasps, '/graspq/predict_grasps', PredictGrasps.Request())
    assert not pr.success and 'no evaluations' in pr.message
    gen = call(node, GenerateCandidates, '/graspq/generate_candidates',
               GenerateCandidates.Request(object_id=OBJECT, hand='nope'))
    assert not gen.success and 'nope' in gen.message
    goal = ExecuteGrasp.Goal(min_tries=3, max_tries=5)
    goal.candidate.id = 'never-generated'
    result = _execute(suite, goal)
    assert not result.success and 'unknown candidate' in result.message
    assert rank(node, max_grasps=1).success  # still serving


def _execute(suite, goal, feedback=None, cancel_when=None, timeout=600):
    handle_future = suite['action'].send_goal_async(
        goal, feedback_callback=(lambda f: feedback.append(f.feedback)) if feedback is not None
        else None)
    assert wait_for(handle_future.done, 30)
    handle = handle_future.result()
    assert handle.accepted
    if cancel_when is not None:
        assert wait_for(cancel_when, 120), 'cancel condition never met'
        cancel = handle.cancel_goal_async()
        assert wait_for(cancel.done, 30)
    result_future = handle.get_result_async()
    assert wait_for(result_future.done, timeout)
    suite['last_status'] = result_future.result().status
    return result_future.result().result


def _top_down_goal(min_tries=3, max_tries=3):
    from graspq_core.execution.handmade import top_down_candidate
    from graspq_core.simulation.world import World
    from graspq_core.objects import load_object
    from graspq_nodes.conversions import candidate_to_msg
    world = World.create(load_object(OBJECT, variant='light'), HAND)
    try:
        candidate = top_down_candidate(world, candidate_id='top-down-test')
    finally:
        world.close()
    return ExecuteGrasp.Goal(candidate=candidate_to_msg(candidate), variant='light',
                             min_tries=min_tries, max_tries=max_tries)


def test_execute_feedback_tries_and_bag(suite):
    from graspq_core.bags import read_tries
    feedback = []
    result = _execute(suite, _top_down_goal(3, 3), feedback)
    assert result.success, result.message
    assert len(result.tries) == 3
    assert all(t.score.value in (1, 2) for t in result.tries)
    assert result.cluster_label.value in (GraspClass.ROBUST, GraspClass.FRAGILE, GraspClass.FUTILE)
    steps = [(f.try_index, f.step.value) for f in feedback]
    for t in range(3):
        seq = [s for i, s in steps if i == t]
        assert seq[:2] == [ProtocolStep.INITIAL_POSE, ProtocolStep.ESTIMATE_POSE]
        assert seq == sorted(seq) and seq[-1] >= ProtocolStep.HOLD
    # planned with the tracked (noisy) pose, not the true one
    t0 = result.tries[0]
    d = math.dist([t0.estimated_object_pose.pose.position.x, t0.estimated_object_pose.pose.position.y],
                  [t0.true_object_pose.pose.position.x, t0.true_object_pose.pose.position.y])
    assert 0.0 < d < 0.03
    assert os.path.isdir(result.bag_path)
    recorded = {r.try_id for r in read_tries(result.bag_path)}
    assert {t.try_id for t in result.tries} <= recorded
    suite['bag'] = result.bag_path
    suite['tries'] = result.tries


def test_cancel_mid_protocol_releases_and_stops(suite):
    feedback = []
    result = _execute(suite, _top_down_goal(3, 5), feedback,
                      cancel_when=lambda: any(f.step.value >= ProtocolStep.LIFT for f in feedback))
    assert suite['last_status'] == 5  # CANCELED
    assert not result.success and 'cancel' in result.message
    assert len(result.tries) < 3
    # the executor is usable again afterwards
    again = _execute(suite, _top_down_goal(1, 1))
    assert again.success and len(again.tries) == 1


def test_replay_into_the_evaluator_matches_recorded_metrics(suite, tmp_path):
    if 'bag' not in suite:
        pytest.skip('needs the bag of test_execute_feedback_tries_and_bag')
    node = suite['node']
    evaluated = []
    sub = node.create_subscription(ExperimentalGrasp, '/graspq/experiments/evaluated',
                                   evaluated.append, 50)
    replay = Process([graspq_exe(), 'run', 'graspq_nodes', 'bag_replayer', '--ros-args',
                      '-p', f'bag:={suite["bag"]}', '-p', 'rate:=20.0',
                      '-p', "topics:=['/graspq/experiments']"], str(tmp_path / 'replay.log'))
    try:
        n = len(suite['tries'])
        assert wait_for(lambda: len({e.try_id for e in evaluated}) >= n, 60), replay.output()
        assert wait_for(lambda: replay.proc.poll() is not None, 30)
        assert replay.proc.returncode == 0, replay.output()
    finally:
        replay.stop()
        node.destroy_subscription(sub)
    by_id = {e.try_id: e for e in evaluated}
    for t in suite['tries']:
        e = by_id[t.try_id]
        for name in ('qa1', 'qa2', 'qa3', 'qb1', 'qc1', 'qd1', 'qd2'):
            a, b = getattr(t.metrics, name), getattr(e.metrics, name)
            # the replayed joints come from forward kinematics of the recorded hand pose; QD2, an
            # inverse condition number, turns their last digits into a 1e-5 relative change
            rel = 1e-4 if name == 'qd2' else 1e-6
            assert (math.isnan(a) and math.isnan(b)) or math.isclose(a, b, rel_tol=rel,
                                                                     abs_tol=1e-9), name
        assert t.metrics.force_closure == e.metrics.force_closure


def _tree_hash(path):
    h = hashlib.sha256()
    for root, _, files in sorted(os.walk(path)):
        for name in sorted(files):
            with open(os.path.join(root, name), 'rb') as f:
                h.update(name.encode() + f.read())
    return h.hexdigest()


def test_relabel_offline_leaves_the_input_bag_alone(suite, tmp_path):
    if 'bag' not in suite:
        pytest.skip('needs the bag of test_execute_feedback_tries_and_bag')
    import json

    from graspq_core.bags import read_tries
    before = _tree_hash(suite['bag'])
    out = subprocess.run([graspq_exe(), 'relabel', suite['bag'], '--out', str(tmp_path / 'b2'),
                          '--friction', '0.8', '--model', suite['model'], '--json'],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    original = read_tries(suite['bag'])
    assert summary['tries'] == len(original)
    assert _tree_hash(suite['bag']) == before
    relabelled = read_tries(str(tmp_path / 'b2'))
    assert [r.try_id for r in relabelled] == [r.try_id for r in original]
    assert sum(summary['predicted'].values()) == len(original)
    assert os.path.isfile(summary['table'])


def test_predictor_reload_refuses_a_bad_model_and_keeps_the_old_one(suite, tmp_path):
    node = suite['node']
    bad_dir = suite['tmp'] / 'bad_model'  # in a data folder of the suite
    bad_dir.mkdir()
    (bad_dir / 'card.json').write_text('{"format": "something else"}')

    def set_model(path):
        req = SetParameters.Request(parameters=[Parameter(name='model', value=ParameterValue(
            type=ParameterType.PARAMETER_STRING, string_value=path))])
        return call(node, SetParameters, '/graspq/success_predictor/set_parameters', req).results[0]

    refused = set_model(str(bad_dir))
    assert not refused.successful and refused.reason
    ok = set_model(suite['model'])
    assert ok.successful, ok.reason
    assert rank(node, max_grasps=2).success
    assert sys.executable and ROOT
