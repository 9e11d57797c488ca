"""The node suite end to end: real rclpy, each node in its own process (`graspq up`).

Covers "rank grasps for object", the ExecuteGrasp action (feedback, bag, cancel), bag replay into
the evaluator, offline relabelling, model reload, and every bad request the README names.
"""

import hashlib
import math
import os
import subprocess
import sys
import time

import pytest

from conftest import (call, execute as _execute, graspq_exe, HAND, OBJECT,
                      Process, rank, resting_pose, ROOT, top_down_goal as _top_down_goal,
                      wait_for)

rclpy = pytest.importorskip('rclpy')
from geometry_msgs.msg import PoseStamped  # noqa: E402
from graspq_msgs.action import ExecuteGrasp  # noqa: E402
from graspq_msgs.msg import ExperimentalGrasp, GraspClass, ProtocolStep  # noqa: E402
from graspq_msgs.srv import EvaluateGrasps, GenerateCandidates, PredictGrasps  # noqa: E402
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue  # noqa: E402
from rcl_interfaces.srv import SetParameters  # noqa: E402
from visualization_msgs.msg import Marker, MarkerArray  # noqa: E402

pytestmark = pytest.mark.ros


def test_rank_grasps_order_fields_and_markers(suite):
    node = suite['node']
    markers = []
    sub = node.create_subscription(MarkerArray, '/graspq/ranked_grasps/markers', markers.append, 10)
    time.sleep(0.5)
    # the pose ranked for, explicitly: earlier goals of the session may have left the object
    # lying where the tracker now sees it
    r = rank(node, max_grasps=5, object_pose=resting_pose(OBJECT, 0.5, 0.0))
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
        # what the closure tells beyond the metrics, for the predictor (closure/features.py)
        from graspq_core.constants import CLOSURE_FEATURES
        assert tuple(g.evaluation.feature_names) == CLOSURE_FEATURES
        assert len(g.evaluation.feature_values) == len(CLOSURE_FEATURES)
        assert g.evaluation.feature_values[0] == len(g.evaluation.contacts)   # n_contacts
        assert g.prediction.candidate_id == g.evaluation.candidate.id and g.prediction.model_id
        assert math.isclose(g.prediction.p_robust + g.prediction.p_fragile
                            + g.prediction.p_futile, 1.0, abs_tol=1e-6)
        assert g.hand_pose.pose.position.z > 0.25  # above the table the object rests on
    assert len({g.evaluation.candidate.id for g in r.grasps}) == len(r.grasps)
    assert wait_for(lambda: markers, 10)
    m = markers[-1].markers
    assert m[0].action == Marker.DELETEALL
    assert len(m) == 2 + 3 * len(r.grasps)   # clear, 3 per grasp, the object's mesh
    assert {x.header.frame_id for x in m} == {'world'}   # the pose given: in its frame
    assert m[-1].ns == 'object' and m[-1].type == Marker.TRIANGLE_LIST and m[-1].points
    # ranked at the tracked pose, the markers are in the tracker's object frame (they follow it)
    markers.clear()
    tracked = rank(node, max_grasps=2)
    assert tracked.success, tracked.message
    assert wait_for(lambda: markers, 10)
    assert {x.header.frame_id for x in markers[-1].markers} == {'object'}
    node.destroy_subscription(sub)
    # every id handed out can be drawn by id: the ranker recorded what rebuilds it
    from graspq_core.candidate_registry import closed_from, lookup
    for g in r.grasps:
        item = lookup(g.evaluation.candidate.id)
        assert item is not None and (item['object_id'], item['hand']) == (OBJECT, HAND)
        p = g.evaluation.candidate.hand_pose.pose.position
        assert math.dist(closed_from(item).position, (p.x, p.y, p.z)) < 1e-9
    first = r.grasps[0].evaluation.candidate.id
    out = subprocess.run([graspq_exe(), 'render', '--object', OBJECT, '--hand', HAND,
                          '--candidate', first, '--out', str(suite['tmp'] / 'first.png')],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0 and "closed from the ranking's pose" in out.stdout, \
        out.stdout + out.stderr


def test_tracked_poses_carry_the_stamp_of_the_ground_truth_they_measured(suite):
    # the executor waits for a tracked pose stamped at or after the truth it published: with
    # arrival order instead, a loaded machine let a try plan on the object before it was put back
    node = suite['node']
    truths, tracked = [], []
    truth_sub = node.create_subscription(PoseStamped, '/graspq/sim/object_pose_true',
                                         truths.append, 100)
    tracked_sub = node.create_subscription(PoseStamped, '/graspq/object_pose', tracked.append, 100)
    try:
        # the two subscriptions match their publishers at different times (CI saw the tracker's
        # estimates of a truth sent 0.27 s before the truth subscription's first message):
        # judge only the estimates of truths sent after this test heard its first one
        assert wait_for(lambda: truths, 20)
        first = truths[0].header.stamp
        first = (first.sec, first.nanosec)

        def judged():
            return [s for s in ((m.header.stamp.sec, m.header.stamp.nanosec) for m in tracked)
                    if s > first]

        assert wait_for(lambda: len(judged()) >= 5, 30), (len(tracked), len(truths))
        node.destroy_subscription(tracked_sub)
        tracked_sub = None
        # an estimate can arrive before this test's copy of the truth it measured
        time.sleep(1.0)
    finally:
        for sub in (truth_sub, tracked_sub):
            if sub is not None:
                node.destroy_subscription(sub)
    published = {(m.header.stamp.sec, m.header.stamp.nanosec) for m in truths}
    measured = judged()
    assert all(stamp in published for stamp in measured), (measured, sorted(published))


def test_ranked_grasps_pass_the_executors_checks_at_the_pose_ranked_for(suite):
    from graspq_core.ranking import GraspPipeline
    from graspq_core.types import Pose
    from graspq_nodes.conversions import candidate_from_msg, pose_to_msg
    pipeline = GraspPipeline(tables=False)
    with pipeline.reachability(OBJECT, HAND) as checker:
        rest = Pose.from_matrix(checker.world.resting_pose(0), 'world')
        r = rank(suite['node'], max_grasps=5, object_pose=pose_to_msg(rest))
        assert r.success and r.grasps, r.message
        for g in r.grasps:   # what the executor's step 3 would find, without noise
            reach = checker.check(candidate_from_msg(g.evaluation.candidate), rest.matrix())
            assert reach.reason == 'ok', (g.rank, reach.reason)


def test_the_evaluator_closes_in_the_resting_pose_nearest_the_given_object_pose(suite):
    import numpy as np
    from graspq_core.objects import load_object
    from graspq_core.ranking import GraspPipeline
    from graspq_core.types import Pose
    from graspq_nodes import conversions as cv
    node = suite['node']
    lying = np.array(load_object(OBJECT).stable_poses()[1][0], float)
    lying[:3, 3] = (0.5, 0.0, 0.05)
    gen = call(node, GenerateCandidates, '/graspq/generate_candidates', GenerateCandidates.Request(
        object_id=OBJECT, hand=HAND, max_candidates=40, seed=1, quiet=True,
        object_pose=cv.pose_to_msg(Pose.from_matrix(lying, 'world'))), 60)
    candidates = list(gen.candidates.candidates)

    def evaluate(pose):
        request = EvaluateGrasps.Request(object_id=OBJECT, candidates=candidates)
        if pose is not None:
            request.object_pose = cv.pose_to_msg(Pose.from_matrix(pose, 'world'))
        answer = call(node, EvaluateGrasps, '/graspq/evaluate_grasps', request, 120)
        assert answer.success, answer.message
        return [(e.closure_status, e.metrics.qa1) for e in answer.evaluations]

    expected = GraspPipeline(tables=False).evaluate(
        OBJECT, [cv.candidate_from_msg(c) for c in candidates], orientation_id=1)
    got = evaluate(lying)
    ok = [r.status == 'ok' for r in expected]
    assert any(ok) and [status == 0 for status, _ in got] == ok
    # bit for bit: a closing is a function of its inputs alone, whatever the node closed before
    # (World._restore; graspq_core/tests/closure/test_purity.py)
    assert [qa1 for status, qa1 in got if status == 0] == \
        [r.metrics.raw['QA1'] for r in expected if r.status == 'ok']
    assert evaluate(lying) != evaluate(None)    # pose 0 (standing) closes otherwise


def test_a_repeated_evaluation_is_answered_from_the_closure_cache(suite):
    """EvaluateGrasps asked twice for the same candidates answers the same evaluations, field for
    field; the second time every closing comes from the evaluator's closure cache."""
    from builtin_interfaces.msg import Time
    node = suite['node']
    upright = resting_pose(OBJECT, 0.45, 0.05)
    candidates = list(call(node, GenerateCandidates, '/graspq/generate_candidates',
                           GenerateCandidates.Request(object_id=OBJECT, hand=HAND,
                                                      max_candidates=24, seed=23, quiet=True,
                                                      object_pose=upright), 60)
                      .candidates.candidates)
    assert candidates
    request = EvaluateGrasps.Request(object_id=OBJECT, candidates=candidates,
                                     object_pose=upright)
    answers = [call(node, EvaluateGrasps, '/graspq/evaluate_grasps', request, 120)
               for _ in range(2)]
    assert all(a.success for a in answers), [a.message for a in answers]
    assert answers[1].message.endswith(f'({len(candidates)} closings from the closure cache)')

    def fields(evaluation):
        for header in (evaluation.header, evaluation.joints.header):
            header.stamp = Time()   # the time of the answer
        return repr(evaluation)     # every field (a NaN metric equals itself; CDR padding varies)

    first, second = ([fields(e) for e in a.evaluations] for a in answers)
    assert len(first) == len(candidates) and first == second
    assert any(e.closure_status == 0 for e in answers[1].evaluations)


def _metric_rows(evaluations):
    fields = ('qa1', 'qa2', 'qa3', 'qb1', 'qb2', 'qb3', 'qc1', 'qc2', 'qd1', 'qd2')
    # repr: exact, and a NaN metric equals itself
    return {e.candidate.id: (e.closure_status, tuple(repr(getattr(e.metrics, f)) for f in fields),
                             e.metrics.force_closure) for e in evaluations}


def _reprs(metrics):
    return tuple(repr(float(v)) for v in metrics.raw.values())


def test_answers_do_not_depend_on_what_the_nodes_served_before(suite, tmp_path, monkeypatch):
    """EvaluateGrasps and RankGrasps give the same answer before and after a varied history of
    requests (other objects, hands and resting poses), equal bit for bit to closings in new
    worlds of this process and to an in-process ranking with its grasp tables cold and warm."""
    import numpy as np
    from graspq_core import grasp_tables
    from graspq_core.closure import close_candidate
    from graspq_core.objects import load_object
    from graspq_core.ranking import GraspPipeline
    from graspq_core.simulation.world import World
    from graspq_core.types import Pose
    from graspq_nodes import conversions as cv
    node = suite['node']
    lying = np.array(load_object(OBJECT).stable_poses()[1][0], float)
    lying[0, 3], lying[1, 3], lying[2, 3] = 0.5, 0.0, lying[2, 3] + 0.30   # on the table
    lying_msg = cv.pose_to_msg(Pose.from_matrix(lying, 'world'))
    candidates = list(call(node, GenerateCandidates, '/graspq/generate_candidates',
                           GenerateCandidates.Request(object_id=OBJECT, hand=HAND,
                                                      max_candidates=60, seed=1, quiet=True,
                                                      object_pose=lying_msg), 60)
                      .candidates.candidates)
    assert candidates

    def evaluate(object_id, msgs, pose_msg):
        answer = call(node, EvaluateGrasps, '/graspq/evaluate_grasps', EvaluateGrasps.Request(
            object_id=object_id, candidates=msgs, object_pose=pose_msg), 120)
        assert answer.success, answer.message
        return _metric_rows(answer.evaluations)

    def ranked(**kw):
        r = rank(node, max_grasps=5, **kw)
        assert r.success, r.message
        return [(g.evaluation.candidate.id, g.prediction.success_probability)
                for g in r.grasps], _metric_rows([g.evaluation for g in r.grasps])

    upright = resting_pose(OBJECT, 0.5, 0.0)
    before = evaluate(OBJECT, candidates, lying_msg)
    ranked_before = ranked(object_pose=upright)
    # a varied history: other objects, hands and poses, published sets, a model-free stage
    ranked(object_id='mug', hand='sdh', object_pose=resting_pose('mug', 0.5, 0.0))
    ranked(hand='sdh', object_pose=upright, seed=11)
    evaluate(OBJECT, candidates[::2], upright)
    ranked(object_pose=lying_msg, seed=2)
    assert evaluate(OBJECT, candidates, lying_msg) == before
    assert ranked(object_pose=upright) == ranked_before

    # closings in new worlds of this process (one world per closing, resting pose 1)
    obj = load_object(OBJECT)
    fresh = {}
    for msg in candidates:
        world = World.create(obj, HAND, None, arm=False)
        try:
            r = close_candidate(obj, HAND, cv.candidate_from_msg(msg), 1, world=world)
        finally:
            world.close()
        fresh[msg.id] = r
    for cid, (status, values, _) in before.items():
        r = fresh[cid]
        assert (status == 0) == (r.status == 'ok'), cid
        if status == 0 and r.metrics is not None:
            assert values == _reprs(r.metrics), cid

    # the ranking in process, grasp tables cold (a cache of its own) and then warm
    monkeypatch.setenv('GRASPQ_CACHE', str(tmp_path / 'cache'))
    grasp_tables.forget_tables()
    pose = cv.pose_from_msg(upright)
    ids, rows = ranked_before
    for attempt in ('cold', 'warm'):
        pipeline = GraspPipeline(tables=True)
        table = pipeline.generate(OBJECT, HAND, 40, 3, pose)
        by_id = {c.id: c for c in table}
        closures = pipeline.closures(OBJECT, HAND, [by_id[cid] for cid, _ in ids], 40, 3, 0, 0)
        for (cid, _), r in zip(ids, closures):
            _, values, _ = rows[cid]
            assert r.status == 'ok' and values == _reprs(r.metrics), (attempt, cid)
    grasp_tables.forget_tables()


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


class _Timed(list):
    """A list that notes when each item arrived (time.monotonic())."""

    def __init__(self):
        super().__init__()
        self.times = []

    def append(self, item):
        self.times.append(time.monotonic())
        super().append(item)


def test_execute_feedback_tries_and_bag(suite):
    from graspq_core.bags import read_tries
    feedback, truths = _Timed(), _Timed()
    truth_sub = suite['node'].create_subscription(PoseStamped, '/graspq/sim/object_pose_true',
                                                  truths.append, 100)
    try:
        result = _execute(suite, _top_down_goal(3, 3), feedback)
    finally:
        suite['node'].destroy_subscription(truth_sub)
    assert result.success, result.message
    assert len(result.tries) == 3
    assert all(t.score.value in (1, 2) for t in result.tries)
    assert result.cluster_label.value in (GraspClass.ROBUST, GraspClass.FRAGILE, GraspClass.FUTILE)
    steps = [(f.try_index, f.step.value) for f in feedback]
    for t in range(3):
        seq = [s for i, s in steps if i == t]
        assert seq[:2] == [ProtocolStep.INITIAL_POSE, ProtocolStep.ESTIMATE_POSE]
        assert seq == sorted(seq) and seq[-1] >= ProtocolStep.HOLD
    # planned with the tracked (noisy) pose, not the true one: compared with the ground truth
    # published while the first try estimated the pose and checked the grasp (the object rests
    # then; the record's true_object_pose is the object at the close, where the fingers may
    # have pushed it 3 cm and more)
    start, end = (next(t for f, t in zip(feedback, feedback.times)
                       if f.try_index == 0 and f.step.value == step)
                  for step in (ProtocolStep.ESTIMATE_POSE, ProtocolStep.APPROACH))
    resting = [m.pose.position for m, t in zip(truths, truths.times) if start <= t <= end]
    assert resting, 'no ground truth heard while the first try estimated the pose'
    estimated = result.tries[0].estimated_object_pose.pose.position
    d = min(math.dist([estimated.x, estimated.y], [p.x, p.y]) for p in resting)
    # tracking noise 3 mm per axis: 1.5 cm in the plane is 5 sigma
    assert 0.0 < d < 0.015, d
    # the post-closure model predicted every try that closed with contact
    assert len(result.predicted_success) == len(result.tries)
    for t, p in zip(result.tries, result.predicted_success):
        assert (0.0 <= p <= 1.0) if t.contacts else math.isnan(p)
    assert os.path.isdir(result.bag_path)
    recorded = {r.try_id for r in read_tries(result.bag_path)}
    assert {t.try_id for t in result.tries} <= recorded
    suite['bag'] = result.bag_path
    suite['tries'] = result.tries


def test_a_try_predicted_below_the_goals_threshold_is_released_instead_of_lifted(suite):
    goal = _top_down_goal(1, 1)
    goal.abort_below_success = 1.0   # no prediction reaches 1: every closed try is released
    feedback = []
    result = _execute(suite, goal, feedback)
    # every try Not valid: the goal falls short of its one valid try and says so
    assert not result.success and result.message.startswith('fell short: 0 valid tries'), \
        result.message
    assert result.cluster_label.value == GraspClass.UNLABELED
    # Not valid tries do not count for the stopping rule: the executor tries again, up to its cap
    assert result.tries and len(result.predicted_success) == len(result.tries)
    for t, p in zip(result.tries, result.predicted_success):
        if t.contacts:
            assert (t.score.value, t.reason, t.last_step.value) == (0, 'predicted_to_fail',
                                                                   ProtocolStep.CLOSE)
            assert 0.0 <= p < 1.0
    if any(t.contacts for t in result.tries):
        assert ProtocolStep.LIFT not in {f.step.value for f in feedback}
    bad = _top_down_goal(1, 1)
    bad.abort_below_success = 2.0
    refused = _execute(suite, bad, [])
    assert not refused.success and 'abort_below_success' in refused.message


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


def test_goals_sent_at_once_queue_and_none_loses_tries_to_another(suite):
    """Three goals from one client at once, and a fourth cancelled while it waits: each of the
    three gets its valid tries (tracked poses are served while goals wait; issue #27 saw the
    first goal's tries end no_pose_estimate), the cancelled one ends at once with none."""
    action = suite['action']
    handles = [action.send(_top_down_goal(2, 2), None, 30) for _ in range(4)]
    assert all(h is not None and h.accepted for h in handles)
    results = [h.get_result_async() for h in handles]
    cancel = handles[3].cancel_goal_async()
    assert action.until(cancel.done, 30) and cancel.result().goals_canceling
    # the waiting goal ends as soon as it is cancelled, before the first goal has finished
    assert action.until(results[3].done, 30)
    assert results[3].result().status == 5 and not results[3].result().result.tries  # CANCELED
    assert not results[0].done()
    assert action.until(lambda: all(r.done() for r in results), 600)
    ids = set()
    for r in results[:3]:
        result = r.result().result
        assert r.result().status == 4 and result.success, result.message   # SUCCEEDED
        valid = [t for t in result.tries if t.score.value in (1, 2)]
        assert len(valid) >= 2, [(t.score.value, t.reason) for t in result.tries]
        assert 'no_pose_estimate' not in {t.reason for t in result.tries}
        ids |= {t.try_id for t in result.tries}
    assert len(ids) == sum(len(r.result().result.tries) for r in results[:3])


def _executed(suite):
    """(bag, tries) of a goal this suite ran: test_execute_feedback_tries_and_bag's, or one run
    now, so the tests that read them run (and can fail) in any order."""
    if 'bag' not in suite:
        result = _execute(suite, _top_down_goal(3, 3))
        assert result.success and result.tries, result.message
        suite['bag'], suite['tries'] = result.bag_path, result.tries
    return suite['bag'], suite['tries']


def test_replay_into_the_evaluator_matches_recorded_metrics(suite, tmp_path):
    _executed(suite)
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
            # the replayed joints come from forward kinematics of the recorded hand pose. QD2 is
            # sigma_min / sigma_max of G_J, built from them: a perturbation eps of its entries moves
            # it by about eps absolutely, which is a large relative change when QD2 is small
            # (seen: 1.3e-4 relative on a loaded machine; 5.1e-5 absolute, QD2 0.065, on a try of
            # a shuffled run); bound it absolutely, at 1e-4
            rel, tol = (1e-4, 1e-4) if name == 'qd2' else (1e-6, 1e-9)
            assert (math.isnan(a) and math.isnan(b)) or math.isclose(a, b, rel_tol=rel,
                                                                     abs_tol=tol), (name, a, b)
        assert t.metrics.force_closure == e.metrics.force_closure


def _tree_hash(path):
    h = hashlib.sha256()
    for root, _, files in sorted(os.walk(path)):
        for name in sorted(files):
            with open(os.path.join(root, name), 'rb') as f:
                h.update(name.encode() + f.read())
    return h.hexdigest()


def test_relabel_offline_leaves_the_input_bag_alone(suite, tmp_path):
    _executed(suite)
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
    bad_dir = suite['data'] / 'bad_model'  # in a data folder of the suite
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
