"""candidate_generator: service /graspq/generate_candidates; publishes /graspq/candidates.

Candidates are approach rays on the object mesh (thesis 3.4), hand poses in the object frame
(frame_id ``object``).
"""

from graspq_msgs.msg import GraspCandidateArray
from graspq_msgs.srv import GenerateCandidates
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from graspq_core.errors import GraspqError
from graspq_core.ranking import GraspPipeline
from graspq_nodes import conversions as cv
from graspq_nodes.spin import declare, run

# Latched: a late subscriber (the evaluator) still gets the last candidate set.
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


class CandidateGenerator(Node):

    def __init__(self, pipeline=None):
        super().__init__('candidate_generator')
        self._default_max = declare(self, 'max_candidates', 200,
                                    'candidates per request when the request says 0')
        self._publish_topic = declare(self, 'publish', True, 'publish each set on /graspq/candidates')
        self._clearance = declare(self, 'table_clearance', 0.01,
                                  'with an object pose: drop candidates whose open hand comes '
                                  'closer than this (m) to the table under the object')
        self.pipeline = pipeline or GraspPipeline()
        self._pub = self.create_publisher(GraspCandidateArray, '/graspq/candidates', LATCHED)
        self.create_service(GenerateCandidates, '/graspq/generate_candidates', self._on_generate,
                            callback_group=ReentrantCallbackGroup())

    def _on_generate(self, request, response):
        try:
            pose = (cv.pose_from_msg(request.object_pose) if request.object_pose.header.frame_id
                    else None)
            candidates, dropped = self.pipeline.generate_counted(
                request.object_id, request.hand,
                request.max_candidates or self._default_max, request.seed, object_pose=pose,
                clearance=self._clearance)
        except GraspqError as exc:
            response.success, response.message = False, str(exc)
            return response
        response.candidates.header.frame_id = 'object'
        response.candidates.header.stamp = self.get_clock().now().to_msg()
        response.candidates.candidates = [cv.candidate_to_msg(c) for c in candidates]
        response.n_generated = len(candidates)
        response.n_in_collision = dropped
        response.success = True
        response.message = (f'{len(candidates)} candidates for {request.object_id} / {request.hand}'
                            f' ({dropped} dropped: hand below the table)')
        if self._publish_topic and not request.quiet:
            self._pub.publish(response.candidates)
        return response


def main(args=None):
    return run(CandidateGenerator, args)


if __name__ == '__main__':
    main()
