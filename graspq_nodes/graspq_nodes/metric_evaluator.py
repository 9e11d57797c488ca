"""metric_evaluator: service evaluate_grasps; evaluates the sets published on candidates onto
evaluations; re-evaluates recorded tries from experiments onto experiments/evaluated (bag replay
relabelling). Names are relative to the node's namespace (/graspq by default).

The hand closes on the object resting in the stable pose nearest the request's ``object_pose``
(the most probable one when it has no frame), as the ranker's in-process path does.

A request is checked whole before any closure runs: one malformed candidate (NaN or non-unit
pose, a hand pose far from the object, unknown hand or joints, another object) answers
``success = false`` naming it. The closures run in blocks and stop when the request's deadline
passes, its caller goes away or the node stops.

Closings are a function of their inputs, so a closing this process made before (for any request,
published set or candidate id) is answered from the process's closure cache
(graspq_core.closure.cache, bounded); the answer's message says how many were.
"""

from graspq_msgs.msg import ExperimentalGrasp, GraspCandidateArray, GraspEvaluationArray
from graspq_msgs.srv import EvaluateGrasps
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup

from graspq_core.errors import GraspqError, InputError
from graspq_core.closure.features import features_of_closure
from graspq_core.ranking import GraspPipeline, ranking_gravity
from graspq_core.relabel import recompute_metrics
from graspq_nodes import conversions as cv
from graspq_nodes import names, qos
from graspq_nodes import validation as check
from graspq_nodes.guard import GuardedNode, Work
from graspq_nodes.spin import declare, run
from graspq_nodes.stage import Stage

#: Candidates closed between two checks of a request's bounds.
BLOCK = 8


class MetricEvaluator(GuardedNode):

    def __init__(self, pipeline=None):
        super().__init__('metric_evaluator')
        self._friction = declare(self, 'friction', 0.4, 'Coulomb friction for the metrics (> 0)',
                                 read_only=True)
        if not 0 < self._friction <= check.MAX_FRICTION:
            raise InputError(f'friction must be in (0, {check.MAX_FRICTION:g}], '
                             f'got {self._friction}')
        self._cap = check.declare_cap(self, 'max_candidates_limit', check.MAX_CANDIDATES,
                                      'candidates per request or published set')
        self.workspace = check.Workspace.declare(self)
        self.stage = Stage(self, pipeline or GraspPipeline())
        self.pipeline = self.stage.pipeline
        self._eval_pub = self.create_publisher(GraspEvaluationArray, names.EVALUATIONS,
                                               qos.LATCHED)
        self._exp_pub = self.create_publisher(ExperimentalGrasp, names.EXPERIMENTS_EVALUATED,
                                              qos.RECORDS)
        self.guarded_service(EvaluateGrasps, names.EVALUATE_GRASPS, self._on_evaluate,
                             callback_group=ReentrantCallbackGroup())
        topics = MutuallyExclusiveCallbackGroup()
        self.guarded_subscription(GraspCandidateArray, names.CANDIDATES, self._on_candidates,
                                  qos.LATCHED, callback_group=topics)
        self.guarded_subscription(ExperimentalGrasp, names.EXPERIMENTS, self._on_experiment,
                                  qos.RECORDS, callback_group=topics)

    def _parse(self, object_key, obj, msg, what, hands):
        if msg.hand not in hands:   # resolved once per request and hand name
            hands[msg.hand] = self.stage.hand(msg.hand)
        hand_key, hand = hands[msg.hand]
        c = check.candidate(msg, what, hand)
        if c.object_id and c.object_id not in (obj.id, object_key):
            raise InputError(f'{what} {c.id!r} is for {c.object_id}, not {obj.id}')
        c.hand = hand_key
        return c

    def _closures(self, object_key, candidates, friction, work, orientation_id=0):
        """Closure results of candidates in resting pose ``orientation_id``, BLOCK at a time,
        checking ``work`` between blocks.

        A closing has an armless world to itself while it runs (lent by
        graspq_core.closure.closure_world from the process's pool), and every closing starts from
        the world's saved resting state: the answer does not depend on which thread or world
        serves the request or on what was closed before.
        """
        results = []
        for start in range(0, len(candidates), BLOCK):
            work.check()
            results += self.pipeline.evaluate(object_key, candidates[start:start + BLOCK],
                                              friction, orientation_id)
        return results

    def _features(self, obj, candidate, result, gravity):
        """The closure features of an evaluation (None without a grasp with metrics)."""
        if result.status != 'ok' or result.metrics is None:
            return None
        return features_of_closure(obj, self.pipeline.hand(candidate.hand), result, gravity)

    def _on_evaluate(self, request, response, work):
        if not request.candidates:
            raise InputError('no candidates to evaluate')
        check.count(len(request.candidates), self._cap, 'the number of candidates')
        check.finite(request.friction, 'friction (0 = default)', 0.0, check.MAX_FRICTION)
        object_key, obj = self.stage.object(request.object_id
                                            or request.candidates[0].object_id)
        hands = {}
        candidates = [self._parse(object_key, obj, msg, f'candidates[{i}]', hands)
                      for i, msg in enumerate(request.candidates)]
        first = {}
        for i, c in enumerate(candidates):
            # evaluations, predictions and rankings name a candidate by its id
            if first.setdefault(c.id, i) != i:
                raise InputError(f'candidates[{i}] has the id {check.brief(c.id)} of '
                                 f'candidates[{first[c.id]}]: ids name one candidate each')
        pose = (self.workspace.object_pose(request.object_pose)
                if request.object_pose.header.frame_id else None)
        results = self._closures(object_key, candidates, request.friction or self._friction,
                                 work, self.pipeline.resting_pose_of(object_key, pose))
        stamp = self.get_clock().now().to_msg()
        gravity = ranking_gravity(pose)
        response.evaluations = [
            cv.evaluation_to_msg(msg, r, stamp, features=self._features(obj, c, r, gravity))
            for msg, c, r in zip(request.candidates, candidates, results)]
        ok = sum(e.closure_status == 0 for e in response.evaluations)
        cached = sum(bool(r.info.get('cached')) for r in results)
        response.success = True
        response.message = (f'{ok} of {len(response.evaluations)} candidates closed on the object'
                            f' ({cached} closings from the closure cache)')
        return response

    def _on_candidates(self, msg):
        """A published set: every entry gets an evaluation, a malformed one an error entry."""
        if not msg.candidates:
            return
        check.count(len(msg.candidates), self._cap, 'the published candidate set')
        object_key, obj = self.stage.object(msg.candidates[0].object_id)
        out, parsed, hands = [None] * len(msg.candidates), [], {}
        for i, c in enumerate(msg.candidates):
            try:
                parsed.append((i, self._parse(object_key, obj, c, 'candidate', hands)))
            except GraspqError as exc:
                out[i] = cv.error_evaluation(c, str(exc))
        work = Work(self, self.request_timeout)
        results = self._closures(object_key, [c for _, c in parsed], self._friction, work)
        stamp = self.get_clock().now().to_msg()
        gravity = ranking_gravity(None)
        for (i, c), result in zip(parsed, results):
            out[i] = cv.evaluation_to_msg(msg.candidates[i], result, stamp,
                                          features=self._features(obj, c, result, gravity))
        array = GraspEvaluationArray(evaluations=out)
        array.header.frame_id = 'object'
        array.header.stamp = stamp
        self._eval_pub.publish(array)

    def _on_experiment(self, msg):
        check.contacts(msg.contacts, f'try {msg.try_id}')
        self.stage.object(msg.object_id)
        self.stage.hand(msg.hand)
        record = cv.experimental_grasp_from_msg(msg)
        record = recompute_metrics(record, friction=self._friction, pipeline=self.pipeline)
        self._exp_pub.publish(cv.experimental_grasp_to_msg(record, msg.header.stamp))


def main(args=None):
    return run(MetricEvaluator, args, threads=4)


if __name__ == '__main__':
    main()
