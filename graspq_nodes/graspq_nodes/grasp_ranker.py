"""grasp_ranker: service rank_grasps, "rank grasps for object" (names relative to the node's
namespace, /graspq by default).

It composes the other stages through their services (names are parameters), so another candidate
generator or predictor can be plugged in; ``in_process: true`` runs the same stages in this
process instead (no generator / evaluator / predictor nodes needed). Either way the ranker gives
the model the object's context (mass and volume from the library or the mesh, gravity in the
object frame from the object pose) and, with ``reachable_only`` (default), hands out only grasps
the executor's arm can carry out at the object pose (graspq_core's ReachabilityChecker: IK of
the pre-grasp, grasp and lifted poses, robot clear of the table, checked in predicted order);
its message counts what it dropped by reason. The ranked grasps are published as markers on
ranked_grasps/markers, coloured by predicted success, with the object's mesh: in the tracker's
tf frame of the object (``object_frame``) when ranked at the tracked pose, so RViz and Foxglove
draw them on the object wherever tf puts it; in the request's frame when it gave a pose.

A stage that does not answer within ``stage_timeout``, disappears from the graph while it works on
a request, is restarted while it works on one, or answers an error gives the caller
``success = false`` naming the stage and which of these it was; the wait also ends when the
caller goes away, the request's own deadline passes or the node stops. The ranker tells them
apart by the stage's reply writers on the DDS graph, looked at every PRESENCE_POLL s: a new
writer of the same node while the one asked is still listed is a restarted stage (its node died:
``graspq up`` restarts it within seconds, long before DDS drops the dead one at the end of its
20 s lease); the one asked gone is a stage that left (stopped, or dead or stalled for the whole
lease: DDS cannot tell a stopped process from a dead one); the one asked still there at the
timeout is alive but not answering (stalled or busy).
"""

import math
import threading
import time
from collections import Counter
from concurrent.futures import ThreadPoolExecutor

from geometry_msgs.msg import PoseStamped, Vector3
from graspq_msgs.msg import GraspEvaluation, RankedGrasp
from graspq_msgs.srv import EvaluateGrasps, GenerateCandidates, PredictGrasps, RankGrasps
from rclpy.callback_groups import ReentrantCallbackGroup
from visualization_msgs.msg import MarkerArray

from graspq_core.errors import GraspqError, InputError
from graspq_core.ranking import (GraspPipeline, feature_row, ranked_order, ranking_context,
                                 ranking_gravity)
from graspq_nodes import conversions as cv
from graspq_nodes import names, qos
from graspq_nodes import validation as check
from graspq_nodes.guard import Cancelled, GuardedNode
from graspq_nodes.markers import grasp_markers
from graspq_nodes.metric_evaluator import BLOCK
from graspq_nodes.policy import check_name
from graspq_nodes.spin import declare, run

#: Seconds between two looks at a stage's presence while waiting for its answer.
PRESENCE_POLL = 0.2
#: Seconds to look for a restarted stage after the one asked left the graph, before the request
#: fails saying it left (graspq up restarts a dead stage at once; it is on the graph in 2-3 s).
RESTART_GRACE = 3.0
#: Seconds to wait for a stage that is not on the graph (yet) before the request fails.
SERVICE_WAIT = 5.0
#: Seconds a new stage client waits after it first sees the service, before its first call.
CLIENT_SETTLE = 0.5
#: Seconds without calls after which the ranker destroys its client of a stage.
CLIENT_IDLE = 2.0
#: Reachable candidates per EvaluateGrasps call: the evaluator closes (or looks up) one chunk
#: while the ranker checks the arm's reach of the next ones.
EVALUATE_CHUNK = 32
#: EvaluateGrasps calls of one request in flight at once.
EVALUATE_CALLS = 2


def _finite(value, default=-1.0):
    return value if math.isfinite(value) else default


class StageError(GraspqError):
    """A stage service failed, went away or did not answer."""


class _Until:
    """A request's :class:`~graspq_nodes.guard.Work` that also stops when ``stopped()`` returns
    an exception (raised by :meth:`check`): a ranking whose other thread failed stops too."""

    def __init__(self, work, stopped):
        self._work, self._stopped = work, stopped
        self.deadline, self.timeout = work.deadline, work.timeout

    def check(self):
        reason = self._stopped()
        if reason is not None:
            raise reason
        self._work.check()


class GraspRanker(GuardedNode):

    def __init__(self):
        super().__init__('grasp_ranker')
        self._in_process = declare(self, 'in_process', False,
                                   'run the stages in this process instead of calling services',
                                   read_only=True)
        self._default_candidates = declare(self, 'max_candidates', 200,
                                           'candidates generated per request when it says 0',
                                           read_only=True)
        self._cap = check.declare_cap(self, 'max_candidates_limit', check.MAX_CANDIDATES,
                                      'candidates per request')
        check.count(self._default_candidates, self._cap, 'max_candidates')
        self._timeout = declare(self, 'stage_timeout', 60.0, 's to wait for each stage',
                                read_only=True)
        check.finite(self._timeout, 'stage_timeout', 0.1, 3600.0)
        self.workspace = check.Workspace.declare(self)
        services = {s: declare(self, f'{s}_service', s, f'service of the {s} stage',
                               read_only=True)
                    for s in (names.GENERATE_CANDIDATES, names.EVALUATE_GRASPS,
                              names.PREDICT_GRASPS)}
        model = declare(self, 'model', '', "in-process mode: model directory in data_dirs ('' = "
                        'the shipped model)', read_only=True)
        self._reachable_only = declare(self, 'reachable_only', True,
                                       'hand out only grasps the executor can carry out at the '
                                       'object pose (world frame of the executor)',
                                       read_only=True)
        self._object_frame = declare(self, 'object_frame', 'object',
                                     "the tracker's tf frame of the object: markers of grasps "
                                     'ranked at the tracked pose are drawn in it, so they follow '
                                     "the object ('' = in the pose's frame)", read_only=True)
        self._pose_wait = declare(self, 'pose_wait_s', 5.0,
                                  's a request without an object pose waits for the first '
                                  'tracked pose (a stack may ask before its tracker runs)',
                                  read_only=True)
        check.finite(self._pose_wait, 'pose_wait_s', 0.0, 600.0)
        self._latest_pose = None
        self._pose_lock = threading.Lock()
        self._first_pose = threading.Event()
        group = ReentrantCallbackGroup()
        from graspq_nodes.stage import Stage
        # objects and hands under the node's file policy: the context and the arm's checks need
        # them in both modes
        sampler = declare(self, 'sampler', 'table',
                          "in-process mode: candidate sampler, 'table' or 'thesis'",
                          read_only=True)
        from graspq_core.candidates import SAMPLERS, CandidateParams
        if sampler not in SAMPLERS:
            raise InputError(f'sampler must be one of {", ".join(SAMPLERS)}, got {sampler!r}')
        self.stage = Stage(self, GraspPipeline(CandidateParams(sampler=sampler)))
        self.pipeline = self.stage.pipeline
        if self._in_process:
            from graspq_nodes.success_predictor import load_allowed
            self.predictor, self.model_id = load_allowed(self.stage.policy, model)
        else:
            # one client per stage, shared by the calls (see _call for why not one per call);
            # a call that is abandoned retires it, so the stage sees no client left once no
            # other call uses it (Work.check) and work this ranker abandons stops there too
            self._stage_pool, self._pool_lock = {}, threading.Lock()
            self.guarded_timer(CLIENT_IDLE / 4, self._drop_idle_clients, callback_group=group)
            self._stages = {
                'generate': (GenerateCandidates, services[names.GENERATE_CANDIDATES]),
                'evaluate': (EvaluateGrasps, services[names.EVALUATE_GRASPS]),
                'predict': (PredictGrasps, services[names.PREDICT_GRASPS])}
            self._group = group
        self._markers = self.create_publisher(MarkerArray, names.MARKERS, qos.MARKERS)
        self.guarded_subscription(PoseStamped, names.OBJECT_POSE, self._on_pose, qos.POSE,
                                  callback_group=group)
        self.guarded_service(RankGrasps, names.RANK_GRASPS, self._on_rank, callback_group=group)

    def _on_pose(self, msg):
        pose = self.workspace.object_pose(msg, 'tracked object pose')
        with self._pose_lock:
            self._latest_pose = pose
        self._first_pose.set()

    def _object_pose(self, request, work):
        if request.object_pose.header.frame_id:
            return self.workspace.object_pose(request.object_pose)
        end = time.monotonic() + self._pose_wait
        while not self._first_pose.wait(min(PRESENCE_POLL, max(end - time.monotonic(), 0.0))):
            work.check()   # the caller went away, the deadline passed or the node stops
            if time.monotonic() >= end:
                raise InputError(f'no object pose given and none received on '
                                 f'{self.resolve_topic_name(names.OBJECT_POSE)} within '
                                 f'{self._pose_wait:g} s (pose_wait_s)')
        with self._pose_lock:
            return self._latest_pose

    # --- the stages through their services ------------------------------------------------------
    def _call(self, name, request, work):
        """Call a stage with its shared client.

        A client created for one call lost answers under load: the client sees the service
        before the service has matched the client's reply reader, and rmw_fastrtps drops a reply
        whose reader is not matched within 100 ms ("failed to send response (timeout): client
        will not receive response"), so the call waited for its stage_timeout. A client lives on
        across calls; a new one waits CLIENT_SETTLE s after it first sees the service. It is
        destroyed after CLIENT_IDLE s without calls (:meth:`_drop_idle_clients`), so a stage whose
        direct caller leaves sees no client of this ranker while the ranker is idle.
        """
        with self._pool_lock:
            entry = self._entry(name)
            entry['calls'] += 1
        abandoned = False
        try:
            return self._call_with(entry, request, work)
        except Cancelled:
            abandoned = True
            raise
        except StageError as exc:
            self.get_logger().warning(str(exc))
            raise
        finally:
            with self._pool_lock:
                entry['calls'] -= 1
                entry['last'] = time.monotonic()
                if abandoned and self._stage_pool.get(name) is entry:
                    del self._stage_pool[name]   # retired: the next call makes a new one
                if self._stage_pool.get(name) is not entry and entry['calls'] == 0:
                    self.destroy_client(entry['client'])

    def _entry(self, name):
        # under _pool_lock: the pool's client of a stage, made when missing
        entry = self._stage_pool.get(name)
        if entry is None:
            srv_type, service = self._stages[name]
            entry = self._stage_pool[name] = {
                'client': self.create_client(srv_type, service, callback_group=self._group),
                'calls': 0, 'settled': False, 'last': time.monotonic(), 'seen': None}
        return entry

    def _prepare(self, names):
        """Make the clients of the stages a request will call, so that the CLIENT_SETTLE waits
        of new ones run at the same time (and while earlier stages work), not one after another:
        a thread notes when each new client first sees its service."""
        new = []
        with self._pool_lock:
            for name in names:
                if name not in self._stage_pool:
                    new.append((name, self._entry(name)))
        for name, entry in new:
            threading.Thread(target=self._watch, args=(name, entry), daemon=True,
                             name=f'watch_{name}').start()

    def _watch(self, name, entry):
        end = time.monotonic() + SERVICE_WAIT
        while time.monotonic() < end:
            with self._pool_lock:   # the client is destroyed under this lock only
                if self._stage_pool.get(name) is not entry or entry['seen'] is not None:
                    return
                if entry['client'].service_is_ready():
                    entry['seen'] = time.monotonic()
                    return
            time.sleep(0.01)

    def _drop_idle_clients(self):
        now = time.monotonic()
        with self._pool_lock:
            for name, entry in list(self._stage_pool.items()):
                if entry['calls'] == 0 and now - entry['last'] > CLIENT_IDLE:
                    del self._stage_pool[name]
                    self.destroy_client(entry['client'])

    def _call_with(self, entry, request, work):
        client = entry['client']
        srv = self.resolve_service_name(client.srv_name)
        asked = time.monotonic()
        end = min(asked + self._timeout, work.deadline)
        appeared = not client.service_is_ready()
        while not client.service_is_ready():
            work.check()
            if time.monotonic() > min(end, asked + SERVICE_WAIT):
                raise StageError(f'{srv} is not available')
            time.sleep(PRESENCE_POLL)
        if appeared or not entry['settled']:
            # a new client, or a service that (re)appeared: let it match this client's reader,
            # CLIENT_SETTLE s after the client first saw it (noted by _watch when prepared)
            seen = None if appeared else entry.get('seen')
            wait = CLIENT_SETTLE if seen is None else CLIENT_SETTLE - (time.monotonic() - seen)
            if wait > 0:
                time.sleep(wait)
            entry['settled'] = True
        asked_servers = self._reply_writers(srv)
        done = threading.Event()
        future = client.call_async(request)
        future.add_done_callback(lambda _: done.set())
        try:
            while not done.wait(PRESENCE_POLL):
                work.check()
                if time.monotonic() > end:
                    raise StageError(f'{srv} did not answer in '
                                     f'{min(self._timeout, work.timeout):g} s (it is on the '
                                     'graph: stalled or busy)')
                self._check_server(srv, client, asked_servers)
        except (StageError, Cancelled):
            client.remove_pending_request(future)
            raise
        response = future.result()
        if response is None:
            raise StageError(f'{srv} gave no answer')
        if not response.success:
            raise StageError(f'{srv}: {response.message}')
        return response

    def _reply_writers(self, srv):
        """{endpoint gid: node} of the service's reply writers on the DDS graph."""
        infos = self.get_publishers_info_by_topic(f'rr{srv}Reply', no_mangle=True)
        return {bytes(i.endpoint_gid): f'{i.node_namespace.rstrip("/")}/{i.node_name}'
                for i in infos}

    def _check_server(self, srv, client, asked):
        """Raise StageError when the server a call went to was replaced or left the graph."""
        now = self._reply_writers(srv) if asked else {}
        self._raise_if_restarted(srv, asked, now)
        if not client.service_is_ready() or (asked and not asked.keys() & now.keys()):
            # DDS may drop a dead server (at its lease's end, or sooner when a new process on
            # the host cleans up after it) just before its restarted node appears: look again
            end = time.monotonic() + RESTART_GRACE
            while asked and time.monotonic() < end:
                time.sleep(PRESENCE_POLL)
                self._raise_if_restarted(srv, asked, self._reply_writers(srv))
            raise StageError(f'{srv} left the graph while working on the request (its node '
                             'stopped, or died or stalled for the DDS lease)')

    @staticmethod
    def _raise_if_restarted(srv, asked, now):
        restarted = {node for gid, node in now.items() if gid not in asked} & set(asked.values())
        if restarted:
            raise StageError(f'{srv} was restarted while working on the request ('
                             f'{sorted(restarted)[0]} died and a new one serves it; this '
                             'request was lost with the old one)')

    def _reachable_first(self, request, candidates, object_pose, work, dropped, to_candidate):
        """The candidates the arm reaches at the object pose (checked before closing, so the
        closings go to grasps the executor can carry out); the others counted in ``dropped``."""
        kept = []
        for block in self._reachable_blocks(request, candidates, object_pose, work, dropped,
                                            to_candidate):
            kept += block
        return kept

    def _reachable_blocks(self, request, candidates, object_pose, work, dropped, to_candidate,
                          size=BLOCK):
        """:meth:`_reachable_first` block by block: lists of at least ``size`` reachable
        candidates (the last one may be shorter), in candidate order."""
        if not (self._reachable_only and candidates):
            for start in range(0, len(candidates), size):
                yield list(candidates[start:start + size])
            return
        keys = self.stage.object(request.object_id)[0], self.stage.hand(request.hand)[0]
        kept = []
        for start in range(0, len(candidates), BLOCK):
            work.check()
            block = list(candidates[start:start + BLOCK])
            ok, counts = self.pipeline.reachable(*keys, [to_candidate(c) for c in block],
                                                 object_pose)
            ids = {c.id for c in ok}
            kept += [c for c in block if c.id in ids]
            dropped.update(counts)
            if len(kept) >= size:
                yield kept
                kept = []
        if kept:
            yield kept

    def _rank_services(self, request, object_pose, n_candidates, seed, work, context_of,
                       dropped, originals):
        """(list of (evaluation msg, prediction msg) by predicted success, n_cand, n_eval);
        ``originals`` receives the generated candidate messages by id.

        The reachable candidates go to the evaluator in chunks of EVALUATE_CHUNK, each sent as
        soon as the arm's checks have found it, so the evaluator works on one chunk while this
        node checks the next (at most EVALUATE_CALLS calls in flight); one prediction call
        follows with every closed grasp, as the in-process ranking predicts them together.
        """
        self._prepare(('generate', 'evaluate', 'predict'))
        gen = self._call('generate', GenerateCandidates.Request(
            object_id=request.object_id, hand=request.hand,
            object_pose=cv.pose_to_msg(object_pose), quiet=True,
            max_candidates=n_candidates, seed=seed), work)
        generated = gen.candidates.candidates
        originals.update((c.id, c) for c in generated)
        if not generated:
            return [], 0, 0
        context = context_of()   # after the generator accepted the object and hand
        pose_msg = cv.pose_to_msg(object_pose)
        stop = threading.Event()   # the ranking failed: the evaluate calls in flight give up
        failed = []                # an evaluate call failed: the arm's checks stop
        in_flight = _Until(work, lambda: Cancelled('stopped: the ranking failed')
                           if stop.is_set() else None)
        checking = _Until(work, lambda: failed[0] if failed else None)

        def evaluate(chunk):
            try:
                in_flight.check()   # a chunk queued behind a failed one is not sent at all
                return self._call('evaluate', EvaluateGrasps.Request(
                    object_id=request.object_id, candidates=chunk, object_pose=pose_msg),
                    in_flight).evaluations
            except BaseException as exc:
                failed.append(exc)
                raise

        pool = ThreadPoolExecutor(max_workers=EVALUATE_CALLS, thread_name_prefix='evaluate')
        try:
            calls = [pool.submit(evaluate, chunk) for chunk in self._reachable_blocks(
                request, generated, object_pose, checking, dropped, cv.candidate_from_msg,
                EVALUATE_CHUNK)]
            evaluations = [e for call in calls for e in call.result()]
        except BaseException:
            stop.set()
            # the queued chunks are dropped, not sent to a stage that is gone or failed
            pool.shutdown(wait=True, cancel_futures=True)
            raise
        finally:
            pool.shutdown(wait=True)
        closed = [e for e in evaluations if e.closure_status == GraspEvaluation.CLOSURE_OK]
        if not closed:
            return [], len(generated), 0
        pr = self._call('predict', PredictGrasps.Request(
            evaluations=closed, object_mass=context['object_mass'],
            object_volume=context['object_volume'],
            gravity=Vector3(x=context['gravity_x'], y=context['gravity_y'],
                            z=context['gravity_z'])), work)
        if len(pr.predictions) != len(closed):
            raise StageError('the predictor answered another number of predictions')
        # by calibrated probability, then the model's own score, then QC1: never by the order
        # the candidates were generated in
        pairs = sorted(zip(closed, pr.predictions),
                       key=lambda ep: (-ep[1].success_probability, -ep[1].ranking_score,
                                       -_finite(ep[0].metrics.qc1)))
        return pairs, len(generated), len(closed)

    # --- the same stages in this process ----------------------------------------------------------
    def _rank_in_process(self, request, object_pose, n_candidates, seed, work, context_of,
                         dropped, originals):
        """The steps of GraspPipeline.rank, with the request's bounds checked between blocks."""
        from graspq_nodes.success_predictor import predict_rows
        object_key, _ = self.stage.object(request.object_id)
        hand_key, _ = self.stage.hand(request.hand)
        generated = self.pipeline.generate(object_key, hand_key, n_candidates, seed,
                                           object_pose)
        candidates = self._reachable_first(request, generated, object_pose, work, dropped,
                                           lambda c: c)
        resting = self.pipeline.resting_pose_of(object_key, object_pose)
        originals.update((c.id, cv.candidate_to_msg(c)) for c in candidates)
        context = context_of()
        closures = []
        for start in range(0, len(candidates), BLOCK):
            work.check()
            closures += self.pipeline.evaluate(object_key, candidates[start:start + BLOCK],
                                               orientation_id=resting)
        usable = [(c, r) for c, r in zip(candidates, closures)
                  if r.status == 'ok' and r.metrics is not None]
        obj, hand = self.pipeline.object(object_key), self.pipeline.hand(hand_key)
        gravity = ranking_gravity(object_pose)
        rows = [feature_row(obj, hand, r, context, gravity) for _, r in usable]
        predictions = predict_rows(self.predictor, rows)
        order = ranked_order(predictions, [r.metrics.raw['QC1'] for _, r in usable])
        stamp = self.get_clock().now().to_msg()
        pairs = []
        for i in order:
            c, r = usable[i]
            pairs.append((cv.evaluation_to_msg(cv.candidate_to_msg(c), r, stamp),
                          cv.prediction_to_msg(c.id, predictions[i], self.model_id)))
        return pairs, len(generated), len(usable)

    def _on_rank(self, request, response, work):
        if request.max_grasps == 0:
            raise InputError('max_grasps must be > 0')
        check.count(request.max_grasps, check.MAX_GRASPS, 'max_grasps')
        check.finite(request.min_success_probability, 'min_success_probability', 0.0, 1.0)
        if not request.object_id or not request.hand:
            raise InputError('object_id and hand are required')
        check_name(request.object_id, 'object_id')
        check_name(request.hand, 'hand')
        seed = check.seed(request.seed)
        n_candidates = check.count(request.max_candidates or self._default_candidates, self._cap,
                                   'max_candidates')
        object_pose = self._object_pose(request, work)

        def context_of():
            # resolved where the stages have checked the names: their errors reach the caller
            return ranking_context(self.stage.object(request.object_id)[1], object_pose)

        rank = self._rank_in_process if self._in_process else self._rank_services
        dropped: Counter = Counter()
        originals: dict = {}
        pairs, n_cand, n_eval = rank(request, object_pose, n_candidates, seed, work, context_of,
                                     dropped, originals)
        stamp = self.get_clock().now().to_msg()
        kept, poses, object_poses = [], [], []
        keys = None
        if self._reachable_only and pairs:
            keys = self.stage.object(request.object_id)[0], self.stage.hand(request.hand)[0]
        for evaluation, prediction in pairs:
            if len(kept) >= request.max_grasps:
                break
            if prediction.success_probability < request.min_success_probability:
                dropped['below_min_success'] += 1
                continue
            if keys is not None:   # the arm's checks cost more: only until enough are kept
                work.check()
                # lent for one check: the 24 threads share the pipeline's few checkers
                with self.pipeline.reachability(*keys) as checker:
                    reach = checker.check(cv.candidate_from_msg(evaluation.candidate),
                                          object_pose.matrix())
                if reach.reason != 'ok':
                    dropped[reach.reason] += 1
                    continue
            in_object = cv.pose_from_msg(evaluation.candidate.hand_pose, 'object')
            kept.append((evaluation, prediction))
            poses.append(object_pose.compose(in_object))
            object_poses.append(in_object)
        response.n_candidates, response.n_evaluated = n_cand, n_eval
        for i, ((evaluation, prediction), pose) in enumerate(zip(kept, poses)):
            response.grasps.append(RankedGrasp(rank=i + 1, evaluation=evaluation,
                                               prediction=prediction,
                                               hand_pose=cv.pose_to_msg(pose, stamp)))
        self._remember(request, object_pose, kept, originals)
        self._markers.publish(self._marker_array(request, object_pose, poses, object_poses,
                                                 [p.success_probability for _, p in kept],
                                                 stamp))
        response.success = True
        response.message = (f'{len(kept)} grasps ranked of {n_eval} closed '
                            f'({n_cand} candidates)' + ('; dropped: ' + ', '.join(
                                f'{k} {v}' for k, v in sorted(dropped.items()))
                                if dropped else ''))
        return response

    def _remember(self, request, object_pose, kept, originals):
        """Record what rebuilds each handed-out candidate (graspq_core.candidate_registry), so
        `graspq render --candidate ID` draws any id this service answered."""
        from graspq_core.candidate_registry import entry, remember
        if not kept:
            return
        object_key, hand_key = self.stage.object(request.object_id)[0], \
            self.stage.hand(request.hand)[0]
        resting = self.pipeline.resting_pose_of(object_key, object_pose)
        items = []
        for evaluation, _ in kept:
            c = evaluation.candidate
            generated = cv.candidate_from_msg(originals.get(c.id, c))
            items.append(entry(generated, object_key, hand_key, resting,
                               cv.pose_from_msg(c.hand_pose, 'object')))
        try:
            remember(items)
        except OSError as exc:
            self.get_logger().warning(f'candidate registry not written: {exc}')

    def _marker_array(self, request, object_pose, poses, object_poses, success, stamp):
        """The ranked grasps and the object's mesh: in the tracker's object frame when ranked
        at the tracked pose (they follow the object on /tf), else in the given pose's frame."""
        from graspq_nodes.markers import object_marker
        tracked = not request.object_pose.header.frame_id
        if tracked and self._object_frame:
            frame, grasp_poses, mesh_pose = self._object_frame, object_poses, None
        else:
            frame, grasp_poses, mesh_pose = object_pose.frame_id, poses, object_pose
        out = grasp_markers(grasp_poses, success, frame, stamp)
        obj = self.stage.object(request.object_id)[1]
        out.markers.append(object_marker(obj.mesh, frame, stamp, mesh_pose))
        return out


def main(args=None):
    # Each RankGrasps call blocks one thread while it waits for the stages' answers, which other
    # threads receive: enough threads for concurrent calls.
    return run(GraspRanker, args, threads=24)


if __name__ == '__main__':
    main()
