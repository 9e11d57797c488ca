"""A node answering every graspq service and the action with canned data (interface tests only).

It checks the interfaces over real rclpy, not the science: the real nodes live in graspq_nodes.
"""

import time

import rclpy
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.node import Node

from graspq_msgs.action import ExecuteGrasp
from graspq_msgs.msg import (ExperimentalGrasp, GraspCandidate, GraspClass, GraspEvaluation,
                             GraspOutcome, GraspPrediction, ProtocolStep, RankedGrasp)
from graspq_msgs.srv import EvaluateGrasps, GenerateCandidates, PredictGrasps, RankGrasps


def _candidate(i, object_id, hand):
    c = GraspCandidate(id=f'c{i}', object_id=object_id, hand=hand, preshape_index=i % 4)
    c.hand_pose.header.frame_id = 'object'
    c.hand_pose.pose.position.z = 0.1 + 0.01 * i
    c.hand_pose.pose.orientation.w = 1.0
    c.alpha, c.standoff, c.roll = 0.1 * i, 0.01, 0.0
    return c


class CannedServer(Node):

    def __init__(self):
        super().__init__('canned_interfaces_server')
        group = ReentrantCallbackGroup()
        self.create_service(GenerateCandidates, '/canned/generate_candidates', self._generate,
                            callback_group=group)
        self.create_service(EvaluateGrasps, '/canned/evaluate_grasps', self._evaluate,
                            callback_group=group)
        self.create_service(PredictGrasps, '/canned/predict_grasps', self._predict,
                            callback_group=group)
        self.create_service(RankGrasps, '/canned/rank_grasps', self._rank, callback_group=group)
        self._action = ActionServer(
            self, ExecuteGrasp, '/canned/execute_grasp', self._execute,
            goal_callback=lambda goal: GoalResponse.ACCEPT,
            cancel_callback=lambda handle: CancelResponse.ACCEPT, callback_group=group)

    def _generate(self, request, response):
        n = request.max_candidates or 3
        response.candidates.header.frame_id = 'object'
        response.candidates.candidates = [_candidate(i, request.object_id, request.hand)
                                          for i in range(n)]
        response.n_generated, response.success, response.message = n, True, 'canned'
        return response

    def _evaluate(self, request, response):
        for c in request.candidates:
            e = GraspEvaluation(candidate=c, closure_status=GraspEvaluation.CLOSURE_OK)
            e.metrics.qa1, e.metrics.force_closure = 0.5, True
            e.metrics.qb2 = float('nan')
            response.evaluations.append(e)
        response.success, response.message = True, 'canned'
        return response

    def _predict(self, request, response):
        for e in request.evaluations:
            response.predictions.append(GraspPrediction(
                candidate_id=e.candidate.id, grasp_class=GraspClass(value=GraspClass.ROBUST),
                p_robust=0.7, p_fragile=0.2, p_futile=0.1, success_probability=0.8,
                model_id='canned'))
        response.model_id, response.success, response.message = 'canned', True, 'canned'
        return response

    def _rank(self, request, response):
        if request.max_grasps == 0:
            response.success, response.message = False, 'max_grasps must be > 0'
            return response
        for i in range(request.max_grasps):
            g = RankedGrasp(rank=i + 1)
            g.evaluation.candidate = _candidate(i, request.object_id, request.hand)
            g.prediction.success_probability = 0.9 - 0.1 * i
            g.hand_pose.header.frame_id = 'world'
            response.grasps.append(g)
        response.success, response.message = True, 'canned'
        return response

    def _execute(self, handle):
        tries = []
        for t in range(handle.request.max_tries or 3):
            for step in range(1, 11):
                if handle.is_cancel_requested:
                    handle.canceled()
                    return ExecuteGrasp.Result(success=False, message='canceled', tries=tries)
                handle.publish_feedback(ExecuteGrasp.Feedback(
                    step=ProtocolStep(value=step), try_index=t, state=f'step {step}'))
                time.sleep(0.03)
            tries.append(ExperimentalGrasp(
                try_id=f'{handle.request.candidate.id}-t{t}', try_index=t,
                score=GraspOutcome(value=GraspOutcome.SUCCESS),
                last_step=ProtocolStep(value=ProtocolStep.RETURN), reason='ok'))
        handle.succeed()
        return ExecuteGrasp.Result(success=True, message='canned', tries=tries,
                                   cluster_label=GraspClass(value=GraspClass.ROBUST))


def main():
    rclpy.init()
    node = CannedServer()
    executor = MultiThreadedExecutor()
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
