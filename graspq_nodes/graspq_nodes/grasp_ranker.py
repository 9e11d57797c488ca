"""grasp_ranker: service /graspq/rank_grasps, "rank grasps for object".

It composes the other stages through their services (names are parameters), so another candidate
generator or predictor can be plugged in; ``in_process: true`` runs the same stages in this
process instead (no generator / evaluator / predictor nodes needed). The ranked grasps are
published as markers on /graspq/ranked_grasps/markers, coloured by predicted success.
"""

import threading

from geometry_msgs.msg import PoseStamped
from graspq_msgs.msg import GraspEvaluation, RankedGrasp
from graspq_msgs.srv import EvaluateGrasps, GenerateCandidates, PredictGrasps, RankGrasps
import numpy as np
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.node import Node
from visualization_msgs.msg import MarkerArray

from graspq_core.errors import GraspqError, InputError
from graspq_core.ranking import GraspPipeline
from graspq_nodes import conversions as cv
from graspq_nodes.markers import grasp_markers
from graspq_nodes.object_tracker import POSE_QOS
from graspq_nodes.spin import declare, run


class StageError(GraspqError):
    """A stage service failed or did not answer."""


class GraspRanker(Node):

    def __init__(self):
        super().__init__('grasp_ranker')
        self._in_process = declare(self, 'in_process', False,
                                   'run the stages in this process instead of calling services')
        self._default_candidates = declare(self, 'max_candidates', 200,
                                           'candidates generated per request when it says 0')
        self._timeout = declare(self, 'stage_timeout', 120.0, 'seconds to wait for each stage')
        names = {s: declare(self, f'{s}_service', f'/graspq/{s}', f'service of the {s} stage')
                 for s in ('generate_candidates', 'evaluate_grasps', 'predict_grasps')}
        model = declare(self, 'model', '', "in-process mode: model directory ('' = default)")
        self._latest_pose = None
        self._pose_lock = threading.Lock()
        group = ReentrantCallbackGroup()
        if self._in_process:
            from graspq_nodes.success_predictor import load_predictor
            self.pipeline = GraspPipeline()
            self.predictor, self.model_id = load_predictor(model)
        else:
            self._stage_clients = {
                'generate': self.create_client(GenerateCandidates, names['generate_candidates'],
                                               callback_group=group),
                'evaluate': self.create_client(EvaluateGrasps, names['evaluate_grasps'],
                                               callback_group=group),
                'predict': self.create_client(PredictGrasps, names['predict_grasps'],
                                              callback_group=group)}
        self._markers = self.create_publisher(MarkerArray, '/graspq/ranked_grasps/markers', 10)
        self.create_subscription(PoseStamped, '/graspq/object_pose', self._on_pose, POSE_QOS,
                                 callback_group=group)
        self.create_service(RankGrasps, '/graspq/rank_grasps', self._on_rank, callback_group=group)

    def _on_pose(self, msg):
        with self._pose_lock:
            self._latest_pose = msg

    def _object_pose(self, request):
        if request.object_pose.header.frame_id:
            return cv.pose_from_msg(request.object_pose)
        with self._pose_lock:
            latest = self._latest_pose
        if latest is None:
            raise InputError('no object pose given and none received on /graspq/object_pose')
        return cv.pose_from_msg(latest)

    def _call(self, name, request):
        client = self._stage_clients[name]
        if not client.wait_for_service(timeout_sec=min(5.0, self._timeout)):
            raise StageError(f'{client.srv_name} is not available')
        done = threading.Event()
        future = client.call_async(request)
        future.add_done_callback(lambda _: done.set())
        if not done.wait(self._timeout):
            client.remove_pending_request(future)
            raise StageError(f'{client.srv_name} did not answer in {self._timeout:.0f} s')
        response = future.result()
        if not response.success:
            raise StageError(f'{client.srv_name}: {response.message}')
        return response

    def _rank_services(self, request, object_pose):
        """(list of (evaluation msg, prediction msg) by predicted success, n_cand, n_eval)."""
        gen = self._call('generate', GenerateCandidates.Request(
            object_id=request.object_id, hand=request.hand,
            object_pose=cv.pose_to_msg(object_pose), quiet=True,
            max_candidates=request.max_candidates or self._default_candidates, seed=request.seed))
        candidates = gen.candidates.candidates
        if not candidates:
            return [], 0, 0
        ev = self._call('evaluate', EvaluateGrasps.Request(object_id=request.object_id,
                                                           candidates=candidates))
        closed = [e for e in ev.evaluations if e.closure_status == GraspEvaluation.CLOSURE_OK]
        if not closed:
            return [], len(candidates), 0
        pr = self._call('predict', PredictGrasps.Request(evaluations=closed))
        pairs = sorted(zip(closed, pr.predictions), key=lambda ep: -ep[1].success_probability)
        return pairs, len(candidates), len(closed)

    def _rank_in_process(self, request, object_pose):
        ranked, n_cand, n_eval = self.pipeline.rank(
            request.object_id, request.hand, self.predictor, max_grasps=1 << 30,
            max_candidates=request.max_candidates or self._default_candidates, seed=request.seed,
            object_pose=object_pose)
        stamp = self.get_clock().now().to_msg()
        pairs = [(cv.evaluation_to_msg(cv.candidate_to_msg(r.candidate), r.closure, stamp),
                  cv.prediction_to_msg(r.candidate.id, r.prediction, self.model_id))
                 for r in ranked]
        return pairs, n_cand, n_eval

    def _on_rank(self, request, response):
        try:
            if request.max_grasps == 0:
                raise InputError('max_grasps must be > 0')
            if not 0.0 <= request.min_success_probability <= 1.0:
                raise InputError('min_success_probability must be in [0, 1]')
            if not request.object_id or not request.hand:
                raise InputError('object_id and hand are required')
            object_pose = self._object_pose(request)
            rank = self._rank_in_process if self._in_process else self._rank_services
            pairs, response.n_candidates, response.n_evaluated = rank(request, object_pose)
        except GraspqError as exc:
            response.success, response.message = False, str(exc)
            return response
        stamp = self.get_clock().now().to_msg()
        kept, poses = [], []
        for evaluation, prediction in pairs:
            if prediction.success_probability < request.min_success_probability:
                continue
            pose = object_pose.compose(cv.pose_from_msg(evaluation.candidate.hand_pose, 'object'))
            kept.append((evaluation, prediction))
            poses.append(pose)
            if len(kept) >= request.max_grasps:
                break
        for i, ((evaluation, prediction), pose) in enumerate(zip(kept, poses)):
            response.grasps.append(RankedGrasp(rank=i + 1, evaluation=evaluation,
                                               prediction=prediction,
                                               hand_pose=cv.pose_to_msg(pose, stamp)))
        self._markers.publish(grasp_markers(poses, [p.success_probability for _, p in kept],
                                            object_pose.frame_id, stamp))
        response.success = True
        response.message = (f'{len(kept)} grasps ranked of {response.n_evaluated} closed '
                            f'({response.n_candidates} candidates)')
        return response


def main(args=None):
    # Each RankGrasps call blocks one thread while it waits for the stages' answers, which other
    # threads receive: enough threads for concurrent calls.
    return run(GraspRanker, args, threads=16)


if __name__ == '__main__':
    main()
