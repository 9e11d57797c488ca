"""grasp_executor: action execute_grasp, the ten-step lift protocol (names relative to the node's
namespace, /graspq by default).

Backends (parameter ``backend``): ``sim`` (the default) simulates the robot in this node; ``ros``
drives an arm and hand through their controllers' topics and watches them through /joint_states
and the tracked pose (:mod:`graspq_nodes.ros_robot`; a real robot, or ``sim_driver``). The bag's
metadata says which (``custom_data: graspq_backend``).

Design of ``sim``: this node owns the simulation (arm, hand, table, free object). It publishes the
object's ground-truth pose on sim/object_pose_true; the object_tracker adds tracking noise and
publishes object_pose, and step 2 of each try plans with the first tracked pose that arrives after
the step began (no pose within ``pose_timeout`` makes the try Not valid). Feedback is sent at each
protocol step of each try; a cancel stops after the object is released. Every try is published on
experiments and written, as it finishes, to a rosbag2 MCAP bag under ``bag_dir``.

Faults: a goal is checked (candidate, variant, tries against ``max_tries_limit``, object and hand
under the file policy) and its scene is built before the scene of the previous goal is released,
so a bad goal aborts with one line and the next good goal runs. An error inside a try aborts the
goal with the tries done and rebuilds the scene for the next goal. On SIGINT / SIGTERM the running
goal stops after its current step (the object released), is aborted with the tries done, and the
node exits.

Goals queue: one runs at a time (there is one robot), the others wait in order of acceptance
without holding an executor thread, so tracked poses, feedback and cancels are served while any
number of goals wait (a waiting goal that blocked a thread starved the tracked-pose subscription
of a 2-core machine: the running goal's tries ended ``no_pose_estimate``). A waiting goal that is
cancelled ends at once, with no tries. A goal that gets fewer than ``min_tries`` valid tries is
aborted with the tries it got, label UNLABELED, and says that it fell short and why.
"""

from collections import Counter, OrderedDict, deque
import os
import threading
import time

from geometry_msgs.msg import PoseStamped
from graspq_msgs.action import ExecuteGrasp
from graspq_msgs.msg import ExperimentalGrasp, GraspCandidateArray, GraspClass, ProtocolStep
from graspq_msgs.srv import TryVerdict
import numpy as np
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.time import Time

from graspq_core.constants import GRASP_CLASSES, PROTOCOL_STEPS, SCORES, UNKNOWN
from graspq_core.errors import GraspqError, InputError
from graspq_core.simulation.mount import ARM_JOINTS
from graspq_nodes import conversions as cv
from graspq_nodes import names, qos
from graspq_nodes import validation as check
from graspq_nodes.guard import GuardedNode, one_line
from graspq_nodes.spin import declare, run

#: Candidates remembered from the candidates topic (oldest forgotten first).
KNOWN_CANDIDATES = 10_000


class GraspExecutor(GuardedNode):

    def __init__(self):
        super().__init__('grasp_executor')
        ro = {'read_only': True}
        self._default_object = declare(self, 'object_id', 'bottle', 'object on the table', **ro)
        self._default_hand = declare(self, 'hand', 'barrett', 'hand on the arm', **ro)
        self._bag_dir = declare(self, 'bag_dir', 'bags/executor',
                                'directory under which each session writes its bag', **ro)
        self._orientation = declare(self, 'orientation_id', 0,
                                    'stable pose of the object on the table (gravity vector)',
                                    **ro)
        self._seed = declare(self, 'seed', 0, 'seed of the arm positioning noise', **ro)
        self._pose_timeout = declare(self, 'pose_timeout', 5.0,
                                     's to wait for a tracked pose in step 2', **ro)
        rate = declare(self, 'publish_rate_hz', 20.0, 'rate of the ground-truth pose topic', **ro)
        self._max_tries = check.declare_cap(self, 'max_tries_limit', check.MAX_TRIES,
                                            'tries per goal')
        self._density = declare(self, 'mesh_density', 1000.0,
                                'kg/m^3 of meshes loaded from data_dirs', **ro)
        self.policy = check.declare_policy(self)
        self.workspace = check.Workspace.declare(self)
        post = declare(self, 'post_closure_model', '',
                       "post-closure model directory in data_dirs ('' = the shipped one, 'none' "
                       '= no post-closure prediction)', **ro)
        self._post_closure = self._load_post_closure(post)
        self._backend = declare(self, 'backend', 'sim',
                                "'sim': this node simulates the robot (the default); 'ros': it "
                                'drives a robot through its controllers (a real one, or '
                                'sim_driver)', **ro)
        if self._backend not in ('sim', 'ros'):
            raise InputError(f"backend must be 'sim' or 'ros', not {self._backend!r}")
        self._urdf = declare(self, 'robot_description', '',
                             "ros backend: the arm + hand URDF file for IK and the collision "
                             "checks ('' = graspq's KUKA iiwa with the hand)", **ro)
        from graspq_nodes.ros_robot import declare_settings
        self._ros_settings = declare_settings(self)
        self._operator = declare(self, 'operator_verdict', False,
                                 'wait for the operator\'s verdict on every judged try '
                                 '(service try_verdict) before the judgement from the tracked '
                                 'pose stands', **ro)
        self._verdict_timeout = declare(self, 'verdict_timeout', 30.0,
                                        's to wait for the operator\'s verdict', **ro)
        if not 0 < self._verdict_timeout <= 3600:
            raise InputError('verdict_timeout must be in (0, 3600]')
        self._verdict = threading.Condition()
        self._verdict_for = None   # try id waiting for a verdict
        self._verdict_said = None
        self._robot = None        # RosRobot of the current scene (ros backend)
        tf_rate = declare(self, 'tf_rate_hz', 30.0,
                          "sim backend: rate of the simulated robot's moving frames on /tf "
                          '(robot_state_publisher style, from the URDF and the simulated joints), '
                          'Hz; 0 = none. With a robot its driver publishes them', **ro)
        frame_prefix = declare(self, 'frame_prefix', '', 'prepended to the URDF link names on '
                               '/tf', **ro)
        if not 0 <= tf_rate <= 1000:
            raise InputError(f'tf_rate_hz must be in [0, 1000], got {tf_rate}')
        self._tf = None
        self._tf_period = 1.0 / tf_rate if tf_rate > 0 else None
        self._joints = None       # {joint name: position} sampled in the stepping thread
        self._next_sample = 0.0
        if not 0 < rate <= 1000 or not 0 < self._pose_timeout <= 60:
            raise InputError('publish_rate_hz must be in (0, 1000] and pose_timeout in (0, 60]')
        if not 0 <= self._orientation <= 100 or not 0 <= self._seed <= check.MAX_SEED:
            raise InputError('orientation_id must be in [0, 100] and seed >= 0')
        self._rng = np.random.default_rng(self._seed)
        self._sim = None          # (key, World, ArmKinematics)
        self._sim_lock = threading.Lock()
        self._truth = None        # latest ground-truth Pose (world frame)
        self._truth_lock = threading.Lock()
        self._tracked = None      # (stamp, ns; Pose)
        self._tracked_event = threading.Condition()
        self._known = OrderedDict()  # candidate id -> GraspCandidate msg seen on candidates
        self._writer = None
        self._goals = 0
        self.bag_path = ''
        self._truth_pub = self.create_publisher(PoseStamped, names.OBJECT_POSE_TRUE, qos.POSE)
        self._exp_pub = self.create_publisher(ExperimentalGrasp, names.EXPERIMENTS, qos.RECORDS)
        topics = ReentrantCallbackGroup()
        self.guarded_subscription(PoseStamped, names.OBJECT_POSE, self._on_tracked, qos.POSE,
                                  callback_group=topics)
        self.guarded_subscription(GraspCandidateArray, names.CANDIDATES, self._on_candidates,
                                  qos.LATCHED, callback_group=topics)
        if self._backend == 'sim':   # with a robot, its driver publishes what it knows
            self.guarded_timer(1.0 / rate, self._publish_truth, callback_group=topics)
            if self._tf_period is not None:
                from graspq_nodes.tf_publishing import RobotTfPublisher
                self._tf = RobotTfPublisher(self, 'world', frame_prefix)
                self.guarded_timer(self._tf_period, self._publish_tf, callback_group=topics)
        # Build the default scene now so the ground-truth pose (hence the tracked pose the ranker
        # plans with) is the real resting pose from the start.
        self._world(self._default_object, self._default_hand, 'light')
        if self._operator:
            self.guarded_service(TryVerdict, names.TRY_VERDICT, self._on_verdict,
                                 callback_group=topics)
        self._queue_lock = threading.Lock()
        self._running = None                # the goal handle that has the robot
        self._waiting = deque()             # accepted goals, in order
        self._dequeued = set()              # goal ids of waiting goals cancelled: end at once
        self._action = ActionServer(
            self, ExecuteGrasp, names.EXECUTE_GRASP, self._execute,
            goal_callback=self._on_goal, handle_accepted_callback=self._on_accepted,
            cancel_callback=self._on_cancel, callback_group=MutuallyExclusiveCallbackGroup())

    # --- topics ---------------------------------------------------------------------------------
    def _on_tracked(self, msg):
        pose = self.workspace.object_pose(msg, 'tracked object pose')
        with self._tracked_event:
            self._tracked = (Time.from_msg(msg.header.stamp).nanoseconds, pose)
            self._tracked_event.notify_all()

    def _on_candidates(self, msg):
        check.count(len(msg.candidates), check.MAX_CANDIDATES, 'the published candidate set')
        for c in msg.candidates:
            if c.id and len(c.id) <= 256:
                self._known[c.id] = c
                self._known.move_to_end(c.id)
        while len(self._known) > KNOWN_CANDIDATES:
            self._known.popitem(last=False)

    def _publish_truth(self, truth=None):
        """Publish the ground truth (``truth``, or the latest) stamped now; returns the stamp
        (ns). Under one lock, so a timer tick cannot stamp an older pose after a newer one."""
        with self._truth_lock:
            if truth is not None:
                self._truth = truth
            if self._truth is None:
                return None
            now = self.get_clock().now()
            self._truth_pub.publish(cv.pose_to_msg(self._truth, now.to_msg()))
            return now.nanoseconds

    # --- tf of the simulated robot ---------------------------------------------------------------
    def _sample_joints(self, world):
        """The world's step listener: the joints, read in the stepping thread (a pybullet client
        is not thread-safe), at most at the tf rate of wall time."""
        now = time.monotonic()
        if now < self._next_sample:
            return
        self._next_sample = now + self._tf_period
        names = list(ARM_JOINTS) + list(world.mhand.names)
        self._joints = dict(zip(names, [*world.arm_positions(), *world.mhand.positions()]))

    def _publish_tf(self):
        """The simulated robot's moving frames, stamped now: sampled by the running try, or read
        here while no goal steps the world."""
        if self._sim_lock.acquire(blocking=False):
            try:
                if self._sim is not None:
                    self._next_sample = 0.0
                    self._sample_joints(self._sim[1])
            finally:
                self._sim_lock.release()
        if self._joints is not None:
            self._tf.publish(self._joints, self.get_clock().now().to_msg())

    def _estimate_pose(self, true_pose):
        """Step 2: publish the ground truth, wait for a tracked pose of the object as it is now:
        one stamped at or after this ground truth (the tracker stamps with what it measured; a
        pose that merely arrives later may still be of the object before it was put back)."""
        asked = self._publish_truth(true_pose)
        with self._tracked_event:
            fresh = self._tracked_event.wait_for(
                lambda: self.stopping.is_set() or (self._tracked is not None
                                                   and self._tracked[0] >= asked),
                timeout=self._pose_timeout)
            if not fresh or self.stopping.is_set():
                return None
            return self._tracked[1]

    # --- the operator -----------------------------------------------------------------------
    def _ask_verdict(self, record):
        """The protocol's verdict hook: wait up to ``verdict_timeout`` for try_verdict."""
        self.get_logger().info(f'try {record.try_id}: judged {record.score} ({record.reason}); '
                               f'waiting {self._verdict_timeout:g} s for the operator '
                               f'({names.TRY_VERDICT})')
        with self._verdict:
            self._verdict_for, self._verdict_said = record.try_id, None
            try:
                self._verdict.wait_for(lambda: self._verdict_said is not None
                                       or self.stopping.is_set(), self._verdict_timeout)
                return self._verdict_said
            finally:
                self._verdict_for = None

    def _on_verdict(self, request, response, work):
        score = request.score.value
        if score >= len(SCORES):
            raise InputError(f'score must be UNKNOWN (0), SUCCESS (1) or FAIL (2), not {score}')
        with self._verdict:
            if self._verdict_for is None:
                raise InputError('no try is waiting for a verdict')
            self._verdict_said = SCORES[score]
            try_id = self._verdict_for
            self._verdict.notify_all()
        note = request.note[:200].replace('\n', ' ')
        self.get_logger().info(f'try {try_id}: operator says {self._verdict_said}'
                               + (f' ({note})' if note else ''))
        response.success, response.message = True, f'{try_id}: {self._verdict_said}'
        return response

    def begin_stop(self):
        super().begin_stop()
        with self._tracked_event:
            self._tracked_event.notify_all()

    # --- simulation -----------------------------------------------------------------------------
    def _load_object(self, object_id, variant):
        from graspq_core.objects import BUILTINS, load_object
        key = self.policy.object(object_id)
        if key in BUILTINS:
            return load_object(key, variant=variant)
        if variant != 'light':
            raise InputError(f'variant {variant!r}: meshes from data_dirs have one mass only')
        return load_object(key, density=self._density)

    def _world(self, object_id, hand, variant):
        """The scene for a goal; a new one is built before the old one is released, so a goal
        that cannot be set up leaves the current scene working."""
        from graspq_core.execution.arm import ArmKinematics
        from graspq_core.simulation.world import World
        key = (object_id, hand, variant)
        if self._sim is None or self._sim[0] != key:
            from graspq_core.hands import load_hand
            obj = self._load_object(object_id, variant)
            # a real arm has its own positioning error: the ros backend adds none
            config = {'arm': {'noise_position': 0.0, 'noise_orientation': 0.0}} \
                if self._backend == 'ros' else None
            world = World.create(obj, load_hand(self.policy.hand(hand)), config)
            robot = None
            try:
                urdf = self._urdf if self._backend == 'ros' and self._urdf else world.urdf_path
                sim = (key, world, ArmKinematics(urdf, world.cfg.arm))
                truth = cv_pose(world.resting_pose(self._orientation))
                if self._backend == 'ros':
                    from graspq_nodes.ros_robot import RosRobot
                    robot = RosRobot(self, world, sim[2], self._ros_settings,
                                     self.stopping.is_set)
            except BaseException:
                world.close()
                raise
            if self._tf is not None:
                world.step_listener = lambda world=world: self._sample_joints(world)
                self._tf.set_robot(world.urdf_path)
                self._joints = None
            old, self._sim, self._truth = self._sim, sim, truth
            old_robot, self._robot = self._robot, robot
            if old_robot is not None:
                old_robot.close()
            if old is not None:
                old[1].close()
        return self._sim[1], self._sim[2]

    def _drop_world(self):
        if self._robot is not None:
            self._robot.close()
            self._robot = None
        if self._sim is not None:
            try:
                self._sim[1].close()
            except Exception:  # noqa: BLE001 - a broken scene is thrown away either way
                pass
            self._sim = None

    def _bag(self):
        from graspq_core.bags import BagWriter
        if self._writer is None:
            name = time.strftime('graspq_%Y%m%d_%H%M%S')
            self.bag_path = os.path.abspath(os.path.join(self._bag_dir, name))
            os.makedirs(self._bag_dir, exist_ok=True)
            self._writer = BagWriter(self.bag_path, custom_data={'graspq_backend': self._backend})
            self._writer.open()
        return self._writer

    def close(self):
        if self._writer is not None:
            self._writer.close()
            self._writer = None
        self._drop_world()

    # --- the action -----------------------------------------------------------------------------
    def _load_post_closure(self, path):
        if path == 'none':
            return None
        from graspq_core.learning.persistence import load_model, post_closure_model_path
        if path == '':
            return load_model(post_closure_model_path())
        from graspq_nodes.success_predictor import load_allowed
        return load_allowed(self.policy, path)[0]

    def _on_goal(self, goal):
        return GoalResponse.REJECT if self.stopping.is_set() else GoalResponse.ACCEPT

    # --- the goal queue: one goal has the robot, the others wait without a thread --------------
    def _on_accepted(self, handle):
        with self._queue_lock:
            if self._running is None:
                self._running = handle
            else:
                self._waiting.append(handle)
                self.get_logger().info(f'goal queued behind {len(self._waiting)} other(s)')
                return
        handle.execute()

    def _on_cancel(self, handle):
        with self._queue_lock:
            if handle in self._waiting:
                self._waiting.remove(handle)
                self._dequeued.add(_goal_key(handle))
            else:
                handle = None
        if handle is not None:
            handle.execute()   # ends at once: it sees its cancel (_end_dequeued)
        return CancelResponse.ACCEPT

    def _start_next(self, finished):
        with self._queue_lock:
            if self._running is None or _goal_key(self._running) != _goal_key(finished):
                return
            self._running = self._waiting.popleft() if self._waiting else None
            following = self._running
        if following is not None:
            following.execute()

    def _end_dequeued(self, handle):
        # the cancel request is accepted before the goal's state becomes CANCELING
        deadline = time.monotonic() + 5.0
        while not handle.is_cancel_requested and time.monotonic() < deadline:
            time.sleep(0.01)
        result = ExecuteGrasp.Result(success=False, message='cancelled before it ran (0 tries)')
        result.bag_path = self.bag_path
        if handle.is_cancel_requested:
            handle.canceled()
        else:
            handle.abort()
        return result

    def _candidate(self, goal):
        c = goal.candidate
        if not c.hand_pose.header.frame_id:
            if c.id not in self._known:
                raise InputError(f'unknown candidate {c.id[:80]!r}: send the full candidate or '
                                 'one published on candidates')
            c = self._known[c.id]
        return check.candidate(c)

    def _setup(self, goal):
        candidate = self._candidate(goal)
        variant = goal.variant or 'light'
        if variant not in ('light', 'heavy'):
            raise InputError(f"variant must be 'light' or 'heavy', not {variant[:40]!r}")
        if goal.max_tries > self._max_tries or goal.min_tries > self._max_tries:
            raise InputError(f'at most {self._max_tries} tries per goal '
                             f'(max_tries_limit), got {max(goal.min_tries, goal.max_tries)}')
        from graspq_core.execution.clusters import StopRule
        rule = StopRule(goal.min_tries or 3, goal.max_tries or 5).validate()
        check.finite(goal.abort_below_success, 'abort_below_success', 0.0, 1.0)
        if goal.abort_below_success > 0 and self._post_closure is None:
            raise InputError('abort_below_success needs a post-closure model '
                             "(post_closure_model is 'none')")
        object_id = candidate.object_id or self._default_object
        hand = candidate.hand or self._default_hand
        if self._backend == 'ros' and (object_id, hand) != (self._default_object,
                                                            self._default_hand):
            raise InputError(f'the ros backend executes on the robot as it is: object '
                             f'{self._default_object!r} and hand {self._default_hand!r} (the '
                             f'object_id and hand parameters), not {object_id[:40]!r} / '
                             f'{hand[:40]!r}')
        with self._sim_lock:
            world, kin = self._world(object_id, hand, variant)
        unknown = set(candidate.preshape) - set(world.hand.joint_names)
        if unknown:
            raise InputError(f'candidate {candidate.id}: preshape names joints the hand does not '
                             f'have: {", ".join(sorted(unknown)[:3])}')
        return candidate, variant, rule, world, kin

    def _execute(self, handle):
        with self._queue_lock:
            dequeued = _goal_key(handle) in self._dequeued
            self._dequeued.discard(_goal_key(handle))
        if dequeued:
            return self._end_dequeued(handle)
        try:
            with self.busy():
                try:
                    return self._execute_goal(handle)
                except Exception as exc:  # noqa: BLE001 - no goal ends the node
                    message = self.report('execute_grasp', exc)
                    result = ExecuteGrasp.Result(success=False, message=message)
                    result.bag_path = self.bag_path
                    handle.abort()
                    return result
        finally:
            self._start_next(handle)

    def _execute_goal(self, handle):
        from graspq_core.execution.clusters import run_cluster
        from graspq_core.execution.protocol import run_protocol, run_try
        from graspq_core.labels import label
        result = ExecuteGrasp.Result()
        if handle.is_cancel_requested or self.stopping.is_set():   # while it waited
            result.success = False
            if self.stopping.is_set():
                handle.abort()
                result.message = 'aborted: the node is shutting down (0 tries done)'
            else:
                handle.canceled()
                result.message = 'cancelled before it ran (0 tries)'
            return result
        try:
            candidate, variant, rule, world, kin = self._setup(handle.request)
        except GraspqError as exc:
            handle.abort()
            result.success, result.message = False, one_line(exc)
            return result

        gate = None
        if self._post_closure is not None:
            from graspq_core.learning.post_closure import PostClosureGate
            gate = PostClosureGate(self._post_closure, handle.request.abort_below_success)

        def predicted():
            last = gate.last if gate is not None else None
            return float('nan') if last is None else float(last['success_probability'])

        def on_step(step, try_index):
            if step == 'INITIAL_POSE' and gate is not None:
                gate.last = None
            handle.publish_feedback(ExecuteGrasp.Feedback(
                step=ProtocolStep(value=PROTOCOL_STEPS.index(step)), try_index=try_index,
                state=f'try {try_index + 1}: {step.lower().replace("_", " ")}',
                predicted_success=predicted()))

        writer = self._bag()
        self._goals += 1
        cluster_id = f'{candidate.id}/o{self._orientation}/{variant}'
        goal_tag = f'{time.strftime("%H%M%S")}-{self._goals}'
        done, predictions = [], []

        def run_one(try_index):
            # the same candidate may be executed by several goals: try ids stay unique
            ids = {'cluster_id': cluster_id, 'group_id': candidate.id,
                   'try_id': f'{cluster_id}/g{goal_tag}/t{try_index}'}
            cancel = lambda: handle.is_cancel_requested or self.stopping.is_set()  # noqa: E731
            if self._robot is not None:
                tried = run_protocol(self._robot, candidate, self._orientation, self._rng,
                                     try_index, ids, on_step, cancel, after_close=gate,
                                     verdict=self._ask_verdict if self._operator else None)
            else:
                tried = run_try(world, kin, candidate, orientation_id=self._orientation,
                                rng=self._rng, try_index=try_index, ids=ids, on_step=on_step,
                                cancel=cancel, estimate_pose=self._estimate_pose,
                                after_close=gate,
                                verdict=self._ask_verdict if self._operator else None)
            if tried.fault:
                self.get_logger().warning(f'try {try_index + 1}: {tried.record.reason} at '
                                          f'{tried.record.last_step}: {tried.fault}')
            if not tried.cancelled:
                predictions.append(predicted())
                writer.write_try(tried.record, tried.stream)
                self._exp_pub.publish(cv.experimental_grasp_to_msg(
                    tried.record, self.get_clock().now().to_msg()))
                done.append(tried.record)
            if self._robot is None:
                self._truth = cv_pose(world.object_pose())
            return tried

        failure = None
        with self._sim_lock:
            try:
                run_cluster(run_one, rule)
            except Exception as exc:  # noqa: BLE001 - the scene may be broken: rebuild it
                failure = exc
                self._drop_world()
        records = list(done)
        result.tries = [cv.experimental_grasp_to_msg(r) for r in records]
        result.predicted_success = predictions[:len(records)]
        valid = [r for r in records if r.score != UNKNOWN]
        short = len(valid) < rule.min_valid
        # a label needs the valid tries the goal asked for: one success is not a Robust grasp
        result.cluster_label = GraspClass(value=GRASP_CLASSES.index(
            ('' if short else label([r.score for r in records])) or 'UNLABELED'))
        result.bag_path = self.bag_path
        if failure is not None:
            handle.abort()
            result.success = False
            result.message = (f'aborted after {len(records)} tries: '
                              f'{self.report("execute_grasp", failure)}')
            return result
        if self.stopping.is_set():
            handle.abort()
            result.success = False
            result.message = f'aborted: the node is shutting down ({len(records)} tries done)'
            return result
        if handle.is_cancel_requested:
            handle.canceled()
            result.success, result.message = False, f'cancelled after {len(records)} tries'
            return result
        scores = ', '.join(r.score for r in records)
        if short:
            handle.abort()
            result.success = False
            reasons = Counter(r.reason for r in records if r.score == UNKNOWN)
            why = ', '.join(f'{reason} x{n}' for reason, n in reasons.most_common())
            result.message = (f'fell short: {len(valid)} valid tries of the {rule.min_valid} '
                              f'asked in {len(records)} tries ({scores}); not valid: {why}')
            return result
        handle.succeed()
        result.success = True
        result.message = (f'{len(records)} tries: {scores} -> '
                          f'{GRASP_CLASSES[result.cluster_label.value]}')
        return result


def _goal_key(handle):
    # a ServerGoalHandle compares by goal id but is not hashable
    return bytes(handle.goal_id.uuid)


def cv_pose(pose_or_matrix):
    from graspq_core.types import Pose
    if isinstance(pose_or_matrix, Pose):
        return pose_or_matrix
    return Pose.from_matrix(pose_or_matrix, 'world')


def main(args=None):
    return run(GraspExecutor, args)


if __name__ == '__main__':
    main()
