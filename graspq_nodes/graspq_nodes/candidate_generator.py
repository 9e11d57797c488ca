"""candidate_generator: service generate_candidates; publishes candidates (names relative to the
node's namespace, /graspq by default).

Candidates come from the ``sampler`` parameter's sampler: ``table`` (default: hands above the
table the object rests on, pre-grasps sized to it) or ``thesis`` (approach rays on the object
mesh, thesis 3.4); hand poses in the object frame (frame_id ``object``). Requests are checked
first (names under the file policy, seed, cap, object pose in the fixed frame and the
workspace); generation is thread-safe and gives the same answer to the same request alone or
among concurrent callers.
"""

from graspq_msgs.msg import GraspCandidateArray
from graspq_msgs.srv import GenerateCandidates
from rclpy.callback_groups import ReentrantCallbackGroup

from graspq_core.errors import InputError
from graspq_core.ranking import GraspPipeline
from graspq_nodes import conversions as cv
from graspq_nodes import names, qos
from graspq_nodes import validation as check
from graspq_nodes.guard import GuardedNode
from graspq_nodes.spin import declare, run
from graspq_nodes.stage import Stage



class CandidateGenerator(GuardedNode):

    def __init__(self, pipeline=None):
        super().__init__('candidate_generator')
        self._default_max = declare(self, 'max_candidates', 200,
                                    'candidates per request when the request says 0',
                                    read_only=True)
        self._cap = check.declare_cap(self, 'max_candidates_limit', check.MAX_CANDIDATES,
                                      'candidates per request')
        self._publish_topic = declare(self, 'publish', True, 'publish each set on candidates',
                                      read_only=True)
        self._clearance = declare(self, 'table_clearance', 0.01,
                                  'with an object pose: drop thesis candidates whose open hand '
                                  'comes closer than this (m) to the table under the object (the '
                                  "table sampler's are clear of it by construction)",
                                  read_only=True)
        sampler = declare(self, 'sampler', 'table',
                          "candidate sampler: 'table' (an object resting on the table) or "
                          "'thesis' (the thesis's approach rays)", read_only=True)
        from graspq_core.candidates import SAMPLERS, CandidateParams
        if sampler not in SAMPLERS:
            raise InputError(f'sampler must be one of {", ".join(SAMPLERS)}, got {sampler!r}')
        check.count(self._default_max, self._cap, 'max_candidates')
        check.finite(self._clearance, 'table_clearance', 0.0, 1.0)
        self.workspace = check.Workspace.declare(self)
        self.stage = Stage(self, pipeline or GraspPipeline(CandidateParams(sampler=sampler)))
        self.pipeline = self.stage.pipeline
        self._pub = self.create_publisher(GraspCandidateArray, names.CANDIDATES, qos.LATCHED)
        self.guarded_service(GenerateCandidates, names.GENERATE_CANDIDATES, self._on_generate,
                             callback_group=ReentrantCallbackGroup())

    def _on_generate(self, request, response, work):
        object_key, obj = self.stage.object(request.object_id)
        hand_key, _ = self.stage.hand(request.hand)
        seed = check.seed(request.seed)
        n = check.count(request.max_candidates or self._default_max, self._cap, 'max_candidates')
        pose = (self.workspace.object_pose(request.object_pose)
                if request.object_pose.header.frame_id else None)
        work.check()
        candidates, dropped = self.pipeline.generate_counted(
            object_key, hand_key, n, seed, object_pose=pose, clearance=self._clearance)
        work.check()
        response.candidates.header.frame_id = 'object'
        response.candidates.header.stamp = self.get_clock().now().to_msg()
        response.candidates.candidates = [cv.candidate_to_msg(c) for c in candidates]
        response.n_generated = len(candidates)
        response.n_in_collision = dropped
        response.success = True
        response.message = (f'{len(candidates)} candidates for {obj.id} / {request.hand}'
                            f' ({dropped} dropped: hand below the table)')
        if self._publish_topic and not request.quiet:
            self._pub.publish(response.candidates)
        return response


def main(args=None):
    return run(CandidateGenerator, args, threads=4)


if __name__ == '__main__':
    main()
