"""Every graspq service and the action round-trip over real rclpy between two processes.

The canned server answers under /canned, beside the session's suite in /graspq.
"""

import math
import os
import sys
import threading

import pytest

from conftest import ROOT, wait_for

rclpy = pytest.importorskip('rclpy')
from rclpy.executors import SingleThreadedExecutor  # noqa: E402

from graspq_msgs.action import ExecuteGrasp  # noqa: E402
from graspq_msgs.msg import GraspClass, GraspEvaluation, GraspOutcome, ProtocolStep  # noqa: E402
from graspq_msgs.srv import (EvaluateGrasps, GenerateCandidates, PredictGrasps,  # noqa: E402
                             RankGrasps)

pytestmark = pytest.mark.ros


@pytest.fixture
def client_node(spawn):
    spawn([sys.executable, os.path.join(ROOT, 'test', 'canned_interfaces_server.py')], 'server')
    rclpy.init()
    node = rclpy.create_node('interfaces_test_client')
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    yield node
    executor.shutdown()
    node.destroy_node()
    rclpy.try_shutdown()
    thread.join(5)


def _call(node, srv_type, name, request, timeout=20.0):
    client = node.create_client(srv_type, name)
    assert client.wait_for_service(timeout_sec=timeout), f'{name} not available'
    future = client.call_async(request)
    assert wait_for(future.done, timeout), f'{name} did not answer'
    return future.result()


def test_services_round_trip(client_node):
    gen = _call(client_node, GenerateCandidates, '/canned/generate_candidates',
                GenerateCandidates.Request(object_id='bottle', hand='barrett', max_candidates=4))
    assert gen.success and gen.n_generated == 4
    assert [c.id for c in gen.candidates.candidates] == ['c0', 'c1', 'c2', 'c3']
    assert gen.candidates.candidates[2].hand_pose.header.frame_id == 'object'

    ev = _call(client_node, EvaluateGrasps, '/canned/evaluate_grasps',
               EvaluateGrasps.Request(object_id='bottle', candidates=gen.candidates.candidates))
    assert ev.success and len(ev.evaluations) == 4
    assert ev.evaluations[0].closure_status == GraspEvaluation.CLOSURE_OK
    assert ev.evaluations[0].metrics.force_closure
    assert math.isnan(ev.evaluations[0].metrics.qb2)  # NaN survives the wire

    pr = _call(client_node, PredictGrasps, '/canned/predict_grasps',
               PredictGrasps.Request(evaluations=ev.evaluations))
    assert pr.success and [p.candidate_id for p in pr.predictions] == ['c0', 'c1', 'c2', 'c3']
    assert pr.predictions[0].grasp_class.value == GraspClass.ROBUST

    rank = _call(client_node, RankGrasps, '/canned/rank_grasps',
                 RankGrasps.Request(object_id='bottle', hand='sdh', max_grasps=2))
    assert rank.success and [g.rank for g in rank.grasps] == [1, 2]
    assert rank.grasps[0].evaluation.candidate.hand == 'sdh'
    bad = _call(client_node, RankGrasps, '/canned/rank_grasps',
                RankGrasps.Request(object_id='bottle', hand='sdh', max_grasps=0))
    assert not bad.success and 'max_grasps' in bad.message


@pytest.fixture
def caller(client_node):
    # spun by the test's own thread: ros2/rclpy#1123 loses goal responses spun elsewhere
    from conftest import ActionCaller
    c = ActionCaller(ExecuteGrasp, '/canned/execute_grasp')
    assert c.wait_for_server(20.0)
    yield c
    c.close()


def test_action_feedback_and_result(caller):
    feedback = []
    goal = ExecuteGrasp.Goal(variant='light', min_tries=3, max_tries=2)
    goal.candidate.id = 'c7'
    send = caller.client.send_goal_async(goal,
                                         feedback_callback=lambda f: feedback.append(f.feedback))
    assert caller.until(send.done, 20)
    handle = send.result()
    assert handle.accepted
    result_future = handle.get_result_async()
    assert caller.until(result_future.done, 30)
    result = result_future.result().result
    assert result.success and result.cluster_label.value == GraspClass.ROBUST
    assert [t.try_id for t in result.tries] == ['c7-t0', 'c7-t1']
    assert all(t.score.value == GraspOutcome.SUCCESS for t in result.tries)
    # Feedback travels on a topic of its own. rclpy (Jazzy) handles a result taken in the same
    # wait as a feedback first and then forgets the goal's feedback callback
    # (ActionClient._remove_pending_result_request), so the feedback published just before
    # the result can be dropped on the client side; every earlier one arrives, in order.
    caller.until(lambda: len(feedback) >= 20, 2)
    steps = [(f.try_index, f.step.value) for f in feedback]
    expected = [(t, s) for t in range(2) for s in range(1, 11)]
    assert steps == expected[:len(steps)] and len(steps) >= len(expected) - 1


def test_action_cancel(caller):
    feedback = []
    goal = ExecuteGrasp.Goal(max_tries=5)
    goal.candidate.id = 'c1'
    send = caller.client.send_goal_async(goal, feedback_callback=lambda f: feedback.append(f))
    assert caller.until(send.done, 20)
    handle = send.result()
    assert caller.until(lambda: len(feedback) >= 3, 20)
    cancel = handle.cancel_goal_async()
    assert caller.until(cancel.done, 20)
    assert len(cancel.result().goals_canceling) == 1
    result_future = handle.get_result_async()
    assert caller.until(result_future.done, 20)
    result = result_future.result()
    assert result.status == 5  # action_msgs/GoalStatus.STATUS_CANCELED
    assert not result.result.success
    assert len(feedback) < 50
    assert ProtocolStep.RETURN == 10
