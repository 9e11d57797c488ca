"""grasp_executor: action /graspq/execute_grasp, the ten-step lift protocol in pybullet.

Design: this node owns the simulation (arm, hand, table, free object). It publishes the object's
ground-truth pose on /graspq/sim/object_pose_true; the object_tracker adds tracking noise and
publishes /graspq/object_pose, and step 2 of each try plans with the first tracked pose that
arrives after the step began (no pose within ``pose_timeout`` makes the try Not valid). Feedback
is sent at each protocol step of each try; a cancel stops after the object is released. Every try
is published on /graspq/experiments and written, as it finishes, to a rosbag2 MCAP bag under
``bag_dir``.
"""

import os
import threading
import time

from geometry_msgs.msg import PoseStamped
from graspq_msgs.action import ExecuteGrasp
from graspq_msgs.msg import ExperimentalGrasp, GraspCandidateArray, GraspClass, ProtocolStep
import numpy as np
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.node import Node

from graspq_core.errors import GraspqError, InputError
from graspq_core.constants import GRASP_CLASSES, PROTOCOL_STEPS
from graspq_nodes import conversions as cv
from graspq_nodes.candidate_generator import LATCHED
from graspq_nodes.object_tracker import POSE_QOS
from graspq_nodes.spin import declare, run


class GraspExecutor(Node):

    def __init__(self):
        super().__init__('grasp_executor')
        self._default_object = declare(self, 'object_id', 'bottle', 'object on the table')
        self._default_hand = declare(self, 'hand', 'barrett', 'hand on the arm')
        self._bag_dir = declare(self, 'bag_dir', 'bags/executor',
                                'directory under which each session writes its bag')
        self._orientation = declare(self, 'orientation_id', 0,
                                    'stable pose of the object on the table (gravity vector)')
        self._seed = declare(self, 'seed', 0, 'seed of the arm positioning noise')
        self._pose_timeout = declare(self, 'pose_timeout', 5.0,
                                     's to wait for a tracked pose in step 2')
        rate = declare(self, 'publish_rate_hz', 20.0, 'rate of the ground-truth pose topic')
        if not rate > 0 or not self._pose_timeout > 0:
            raise InputError('publish_rate_hz and pose_timeout must be > 0')
        self._rng = np.random.default_rng(self._seed)
        self._sim = None          # (key, World, ArmKinematics)
        self._sim_lock = threading.Lock()
        self._truth = None        # latest ground-truth Pose (world frame)
        self._tracked = None      # (receive time, PoseStamped)
        self._tracked_event = threading.Condition()
        self._known = {}          # candidate id -> GraspCandidate msg seen on /graspq/candidates
        self._writer = None
        self._goals = 0
        self.bag_path = ''
        self._truth_pub = self.create_publisher(PoseStamped, '/graspq/sim/object_pose_true',
                                                POSE_QOS)
        self._exp_pub = self.create_publisher(ExperimentalGrasp, '/graspq/experiments', 50)
        topics = ReentrantCallbackGroup()
        self.create_subscription(PoseStamped, '/graspq/object_pose', self._on_tracked, POSE_QOS,
                                 callback_group=topics)
        self.create_subscription(GraspCandidateArray, '/graspq/candidates', self._on_candidates,
                                 LATCHED, callback_group=topics)
        self.create_timer(1.0 / rate, self._publish_truth, callback_group=topics)
        # Build the default scene now so the ground-truth pose (hence the tracked pose the ranker
        # plans with) is the real resting pose from the start.
        self._world(self._default_object, self._default_hand, 'light')
        self._action = ActionServer(
            self, ExecuteGrasp, '/graspq/execute_grasp', self._execute,
            goal_callback=lambda goal: GoalResponse.ACCEPT,
            cancel_callback=lambda handle: CancelResponse.ACCEPT,
            callback_group=MutuallyExclusiveCallbackGroup())  # one goal runs at a time

    # --- topics ---------------------------------------------------------------------------------
    def _on_tracked(self, msg):
        with self._tracked_event:
            self._tracked = (time.monotonic(), msg)
            self._tracked_event.notify_all()

    def _on_candidates(self, msg):
        for c in msg.candidates:
            self._known[c.id] = c

    def _publish_truth(self):
        truth = self._truth
        if truth is not None:
            self._truth_pub.publish(cv.pose_to_msg(truth, self.get_clock().now().to_msg()))

    def _estimate_pose(self, true_pose):
        """Step 2: publish the ground truth, wait for the tracker's next (noisy) pose."""
        self._truth = true_pose
        asked = time.monotonic()
        self._truth_pub.publish(cv.pose_to_msg(true_pose, self.get_clock().now().to_msg()))
        with self._tracked_event:
            fresh = self._tracked_event.wait_for(
                lambda: self._tracked is not None and self._tracked[0] > asked + 0.05,
                timeout=self._pose_timeout)
            if not fresh:
                return None
            return cv.pose_from_msg(self._tracked[1])

    # --- simulation -----------------------------------------------------------------------------
    def _world(self, object_id, hand, variant):
        from graspq_core.execution.arm import ArmKinematics
        from graspq_core.simulation.world import World
        from graspq_core.objects import load_object
        key = (object_id, hand, variant)
        if self._sim is None or self._sim[0] != key:
            if self._sim is not None:
                self._sim[1].close()
            obj = load_object(object_id, variant=variant)
            world = World.create(obj, hand)
            self._sim = (key, world, ArmKinematics(world.urdf_path, world.cfg.arm))
            self._truth = cv_pose(world.resting_pose(self._orientation))
        return self._sim[1], self._sim[2]

    def _bag(self):
        from graspq_core.bags import BagWriter
        if self._writer is None:
            name = time.strftime('graspq_%Y%m%d_%H%M%S')
            self.bag_path = os.path.abspath(os.path.join(self._bag_dir, name))
            os.makedirs(self._bag_dir, exist_ok=True)
            self._writer = BagWriter(self.bag_path)
            self._writer.open()
        return self._writer

    def close(self):
        if self._writer is not None:
            self._writer.close()
            self._writer = None
        if self._sim is not None:
            self._sim[1].close()
            self._sim = None

    # --- the action -----------------------------------------------------------------------------
    def _candidate(self, goal):
        c = goal.candidate
        if not c.hand_pose.header.frame_id:
            if c.id not in self._known:
                raise InputError(f'unknown candidate {c.id!r}: send the full candidate or one '
                                 'published on /graspq/candidates')
            c = self._known[c.id]
        candidate = cv.candidate_from_msg(c)
        if candidate.pose.frame_id != 'object':
            raise InputError('candidate hand_pose must be in the object frame')
        return candidate

    def _execute(self, handle):
        from graspq_core.execution.clusters import StopRule, run_cluster
        from graspq_core.labels import label
        from graspq_core.execution.protocol import run_try
        goal = handle.request
        result = ExecuteGrasp.Result()
        try:
            candidate = self._candidate(goal)
            variant = goal.variant or 'light'
            if variant not in ('light', 'heavy'):
                raise InputError(f"variant must be 'light' or 'heavy', not {variant!r}")
            rule = StopRule(goal.min_tries or 3, goal.max_tries or 5).validate()
            object_id = candidate.object_id or self._default_object
            hand = candidate.hand or self._default_hand
            with self._sim_lock:
                world, kin = self._world(object_id, hand, variant)
        except GraspqError as exc:
            handle.abort()
            result.success, result.message = False, str(exc)
            return result

        def on_step(step, try_index):
            handle.publish_feedback(ExecuteGrasp.Feedback(
                step=ProtocolStep(value=PROTOCOL_STEPS.index(step)), try_index=try_index,
                state=f'try {try_index + 1}: {step.lower().replace("_", " ")}'))

        writer = self._bag()
        self._goals += 1
        cluster_id = f'{candidate.id}/o{self._orientation}/{variant}'
        goal_tag = f'{time.strftime("%H%M%S")}-{self._goals}'

        def run_one(try_index):
            # the same candidate may be executed by several goals: try ids stay unique
            ids = {'cluster_id': cluster_id, 'group_id': candidate.id,
                   'try_id': f'{cluster_id}/g{goal_tag}/t{try_index}'}
            tried = run_try(world, kin, candidate, orientation_id=self._orientation,
                            rng=self._rng, try_index=try_index, ids=ids, on_step=on_step,
                            cancel=lambda: handle.is_cancel_requested,
                            estimate_pose=self._estimate_pose)
            if not tried.cancelled:
                writer.write_try(tried.record, tried.stream)
                self._exp_pub.publish(cv.experimental_grasp_to_msg(
                    tried.record, self.get_clock().now().to_msg()))
            self._truth = cv_pose(world.object_pose())
            return tried

        with self._sim_lock:
            tries = run_cluster(run_one, rule)
        records = [t.record for t in tries if not t.cancelled]
        result.tries = [cv.experimental_grasp_to_msg(r) for r in records]
        result.cluster_label = GraspClass(value=GRASP_CLASSES.index(
            label([r.score for r in records]) or 'UNLABELED'))
        result.bag_path = self.bag_path
        if handle.is_cancel_requested or any(t.cancelled for t in tries):
            handle.canceled()
            result.success, result.message = False, f'cancelled after {len(records)} tries'
            return result
        handle.succeed()
        result.success = True
        result.message = (f'{len(records)} tries: ' + ', '.join(r.score for r in records)
                          + f' -> {GRASP_CLASSES[result.cluster_label.value]}')
        return result


def cv_pose(pose_or_matrix):
    from graspq_core.types import Pose
    if isinstance(pose_or_matrix, Pose):
        return pose_or_matrix
    return Pose.from_matrix(pose_or_matrix, 'world')


def main(args=None):
    return run(GraspExecutor, args)


if __name__ == '__main__':
    main()
