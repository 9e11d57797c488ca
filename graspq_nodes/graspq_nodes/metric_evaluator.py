"""metric_evaluator: service /graspq/evaluate_grasps; evaluates /graspq/candidates onto
/graspq/evaluations; re-evaluates recorded tries from /graspq/experiments onto
/graspq/experiments/evaluated (bag replay relabelling).
"""

from graspq_msgs.msg import ExperimentalGrasp, GraspCandidateArray, GraspEvaluationArray
from graspq_msgs.srv import EvaluateGrasps
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from graspq_core.errors import GraspqError, InputError
from graspq_core.ranking import GraspPipeline
from graspq_core.relabel import recompute_metrics
from graspq_nodes import conversions as cv
from graspq_nodes.spin import declare, run

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


class MetricEvaluator(Node):

    def __init__(self, pipeline=None):
        super().__init__('metric_evaluator')
        self._friction = declare(self, 'friction', 0.4, 'Coulomb friction for the metrics (> 0)')
        if not self._friction > 0:
            raise InputError(f'friction must be > 0, got {self._friction}')
        self.pipeline = pipeline or GraspPipeline()
        self._eval_pub = self.create_publisher(GraspEvaluationArray, '/graspq/evaluations', LATCHED)
        self._exp_pub = self.create_publisher(ExperimentalGrasp, '/graspq/experiments/evaluated', 50)
        self.create_service(EvaluateGrasps, '/graspq/evaluate_grasps', self._on_evaluate,
                            callback_group=ReentrantCallbackGroup())
        topics = MutuallyExclusiveCallbackGroup()
        self.create_subscription(GraspCandidateArray, '/graspq/candidates', self._on_candidates,
                                 LATCHED, callback_group=topics)
        self.create_subscription(ExperimentalGrasp, '/graspq/experiments', self._on_experiment,
                                 50, callback_group=topics)

    def evaluate(self, object_id, candidate_msgs, friction=0.0):
        """Candidate messages -> GraspEvaluation messages (errors per entry, never raised)."""
        stamp = self.get_clock().now().to_msg()
        out, parsed = [None] * len(candidate_msgs), []
        for i, msg in enumerate(candidate_msgs):
            try:
                c = cv.candidate_from_msg(msg)
                if c.pose.frame_id != 'object':
                    raise InputError(f'candidate {c.id}: hand_pose must be in the object frame')
                if object_id and c.object_id and c.object_id != object_id:
                    raise InputError(f'candidate {c.id} is for {c.object_id}, not {object_id}')
                self.pipeline.hand(c.hand)
                parsed.append((i, c))
            except GraspqError as exc:
                out[i] = cv.error_evaluation(msg, str(exc))
        if parsed:
            results = self.pipeline.evaluate(object_id or parsed[0][1].object_id,
                                             [c for _, c in parsed], friction or self._friction)
            for (i, _), result in zip(parsed, results):
                out[i] = cv.evaluation_to_msg(candidate_msgs[i], result, stamp)
        return out

    def _on_evaluate(self, request, response):
        if not request.candidates:
            response.success, response.message = False, 'no candidates to evaluate'
            return response
        if request.friction < 0:
            response.success, response.message = False, 'friction must be >= 0 (0 = default)'
            return response
        try:
            self.pipeline.object(request.object_id or request.candidates[0].object_id)
            response.evaluations = self.evaluate(request.object_id, request.candidates,
                                                 request.friction)
        except GraspqError as exc:
            response.success, response.message = False, str(exc)
            return response
        ok = sum(e.closure_status == 0 for e in response.evaluations)
        response.success = True
        response.message = f'{ok} of {len(response.evaluations)} candidates closed on the object'
        return response

    def _on_candidates(self, msg):
        if not msg.candidates:
            return
        try:
            evaluations = self.evaluate(msg.candidates[0].object_id, msg.candidates)
        except GraspqError as exc:
            self.get_logger().error(f'cannot evaluate the published candidates: {exc}')
            return
        out = GraspEvaluationArray(evaluations=evaluations)
        out.header.frame_id = 'object'
        out.header.stamp = self.get_clock().now().to_msg()
        self._eval_pub.publish(out)

    def _on_experiment(self, msg):
        try:
            record = cv.experimental_grasp_from_msg(msg)
            record = recompute_metrics(record, friction=self._friction, pipeline=self.pipeline)
        except GraspqError as exc:
            self.get_logger().error(f'cannot re-evaluate try {msg.try_id}: {exc}')
            return
        self._exp_pub.publish(cv.experimental_grasp_to_msg(record, msg.header.stamp))


def main(args=None):
    return run(MetricEvaluator, args)


if __name__ == '__main__':
    main()
