"""The ``ros`` robot backend: the lift protocol on an arm and hand driven through their controllers.

:class:`RosRobot` is the :class:`graspq_core.execution.robot.Robot` interface over the topics that
ros2_control's standard controllers expose, so the ten steps run unchanged on a real robot (or on
``sim_driver``, graspq's pybullet world behind the same topics):

* arm: ``control_msgs/action/FollowJointTrajectory`` (the joint_trajectory_controller's action,
  :mod:`graspq_nodes.trajectory_action`) or ``trajectory_msgs/JointTrajectory`` on its command
  topic (``trajectory_interface``: ``auto``, the default, takes the action when its server is up
  at the start of a try, else the topic); arrival judged from ``sensor_msgs/JointState`` within
  ``joint_tolerance`` and the planned duration + ``motion_timeout``, and, through the action,
  the controller's own verdict: a rejected, aborted or cancelled goal or a violated goal
  tolerance ends the try with its reason (``trajectory_rejected``, ``trajectory_aborted``,
  ``trajectory_cancelled``, ``goal_tolerance_violated``, ``path_tolerance_violated``);
* hand: ``JointTrajectory`` position targets (``effort`` = the closing rule's torque limit per
  joint), through the hand controller's FollowJointTrajectory action or its topic (as the arm),
  or ``std_msgs/Float64MultiArray`` for a forward command controller. The closing rule
  is graspq's own (:func:`graspq_core.closure.close_hand`), fed with the measured joint positions
  at the joint-state rate: a joint stops when it lags its target (it is blocked);
* object: the tracked pose (``object_pose``); the hold is judged from it;
* kinematics and collision checks: the arm + hand URDF (``robot_description``) and graspq's
  model of the hand and object in a private pybullet world (the *shadow*), set to the measured
  joints and the tracked pose whenever the protocol asks where things are or what touches what.
  Contacts of the executed grasp are read there: a real hand reports joints, not contacts.

The robot's clock is the stamp of its latest joint state. Safety: trajectories over the URDF's
velocity limits or taking the hand base out of ``hand_workspace_min/max`` are not sent
(``motion_refused``); no joint state for ``feedback_timeout`` s, a stale tracked pose, or a
motion that does not arrive raise :class:`~graspq_core.execution.robot.RobotFault`
(``robot_timeout``): the protocol stops the arm where it is, opens the hand, and ends the try Not
valid.
"""

from dataclasses import dataclass
import threading
import time

from geometry_msgs.msg import PoseStamped
import numpy as np
import rclpy
from rclpy.duration import Duration
from rclpy.time import Time
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from graspq_core.closure import ClosureSettings, read_grasp
from graspq_core.closure.drive import close_hand, Headway, keep_squeezing
from graspq_core.errors import InputError
from graspq_core.execution.feasibility import feasible, translate_z
from graspq_core.execution.robot import Robot, RobotFault
from graspq_core.simulation.mount import ARM_JOINTS
from graspq_core.types import Pose
from graspq_nodes import names, qos

#: s a free-space move takes at least (a zero-length trajectory is refused by controllers)
MIN_MOVE = 0.2
#: s the hand is left to follow the arm after a free-space move
AFTER_MOVE = 0.1
#: s between joint states past which the robot's feedback is reported late (a warning)
LATE_FEEDBACK = 0.25
#: m a free-space detour rises above its start or goal
VIA_HEIGHT = 0.15
#: rad between the checked configurations of a free-space segment
PATH_STEP = 0.02
#: m the swept robot keeps from the object on free-space moves
PATH_CLEARANCE = 0.003
#: m the swept robot may sink into the table model (its own collision shapes touch it)
TABLE_PENETRATION = 0.001
#: joint-state periods from a hand command to the joint states that show it (publish, the
#: driver's next control tick, its joint states: 1 on sim_driver, one more for a loaded
#: machine), allowed for in the closing rule's lag test; 1 and 3 gave the same outcomes on the
#: 12 grasps of ``graspq bench ros-backend``
COMMAND_LATENCY_PERIODS = 2
#: s of joint states over which a closing joint that lags its target must have advanced by
#: less than half its target's advance to count as blocked. On a loaded machine the round trip
#: grew past the latency margin and the Barrett's proximal joints were judged blocked at
#: 0.02 rad, in free space (the try then ended no_contact_on_close); with a 0.1 s window, at
#: load 8-10 on 2 cores, once at 0.58 rad, all three at once: sim_driver's command callback
#: stalls as long as its control loop is late (0.25 s and more, its warnings say)
HEADWAY_WINDOW = 0.3


@dataclass
class RosRobotSettings:
    """The interfaces and limits of the ``ros`` backend (executor parameters of the same names).

    joint_states_topic, arm_command_topic, hand_command_topic, hand_forward_topic : str
    hand_command : 'trajectory' (JointTrajectory, efforts = torque limits) or 'forward'
        (Float64MultiArray of positions, the hand's own torque limits)
    place_service : str, std_srvs/Trigger that puts the object in its resting pose before a
        try (``sim_driver``'s ``place_object``; '' on a real robot: an operator places it)
    feedback_timeout : float, s of wall time without a joint state that ends the try
    motion_timeout : float, s of the robot's clock a motion may take beyond its planned duration
    tracking_timeout : float, s: a tracked pose older than this (robot clock) is lost tracking
    joint_tolerance : float, rad: a joint within this of its goal has arrived
    velocity_scale : float in (0, 1], share of the URDF velocity limits free-space moves use
        (0.15: 1.5 rad/s on the pybullet iiwa model's 10 rad/s; at 5 rad/s a hand grazing the
        object on the way home threw it 5 m)
    trajectory_interface : 'auto' (FollowJointTrajectory when the arm's action server is up at
        the start of a try, else the topics), 'action' or 'topic'
    arm_action, hand_action : str, the controllers' FollowJointTrajectory actions
    hand_workspace_min, hand_workspace_max : (3,) float, m, world box the hand base stays in
    held_margin : float, m, added to the distance within which a lifted object still counts as
        touching the hand: here the distance is inferred from the tracked pose and the joint
        states' forward kinematics (the hand trails its flange by 2.5 mm at the end of the
        lift in the simulation; trackers err by millimetres), not measured
    """

    joint_states_topic: str = '/joint_states'
    arm_command_topic: str = '/arm_controller/joint_trajectory'
    hand_command_topic: str = '/hand_controller/joint_trajectory'
    hand_forward_topic: str = '/hand_controller/commands'
    hand_command: str = 'trajectory'
    trajectory_interface: str = 'auto'
    arm_action: str = '/arm_controller/follow_joint_trajectory'
    hand_action: str = '/hand_controller/follow_joint_trajectory'
    place_service: str = ''
    feedback_timeout: float = 1.0
    motion_timeout: float = 3.0
    tracking_timeout: float = 1.0
    joint_tolerance: float = 0.01
    velocity_scale: float = 0.15
    hand_workspace_min: tuple = (-1.5, -1.5, 0.0)
    hand_workspace_max: tuple = (1.5, 1.5, 2.0)
    held_margin: float = 0.005

    def validate(self):
        if self.hand_command not in ('trajectory', 'forward'):
            raise InputError(f"hand_command must be 'trajectory' or 'forward', not "
                             f'{self.hand_command!r}')
        if self.trajectory_interface not in ('auto', 'action', 'topic'):
            raise InputError(f"trajectory_interface must be 'auto', 'action' or 'topic', not "
                             f'{self.trajectory_interface!r}')
        if not 0 <= float(self.held_margin) <= 0.05:
            raise InputError(f'held_margin must be in [0, 0.05] m, got {self.held_margin}')
        for name in ('feedback_timeout', 'motion_timeout', 'tracking_timeout', 'joint_tolerance'):
            value = float(getattr(self, name))
            if not np.isfinite(value) or not 0 < value <= 600:
                raise InputError(f'{name} must be in (0, 600], got {value}')
        if not 0 < float(self.velocity_scale) <= 1:
            raise InputError(f'velocity_scale must be in (0, 1], got {self.velocity_scale}')
        low, high = np.asarray(self.hand_workspace_min, float), \
            np.asarray(self.hand_workspace_max, float)
        if low.shape != (3,) or high.shape != (3,) or not (low < high).all():
            raise InputError('hand_workspace_min / max must be 3 numbers each, min < max')
        for name in ('joint_states_topic', 'arm_command_topic'):
            if not getattr(self, name):
                raise InputError(f'{name} is empty')
        return self


@dataclass
class _JointSample:
    t: float              # s, the stamp
    arm: np.ndarray       # (7,) rad
    hand: np.ndarray      # (n,) rad
    count: int            # joint states received so far


class RosRobot(Robot):
    """The arm and hand behind ROS controller topics, seen through joint states and a tracker.

    Parameters
    ----------
    node : the rclpy Node it works for: the robot's own node (``<name>_robot``, spun by a
        thread of its own) is made in its namespace and context
    shadow : graspq_core.simulation.world.World of the object and hand (never stepped)
    kin : ArmKinematics of the robot's URDF
    settings : RosRobotSettings
    stopping : callable() -> bool, True when the node is shutting down
    """

    backend = 'ros'

    def __init__(self, node, shadow, kin, settings, stopping=None):
        from rclpy.executors import SingleThreadedExecutor
        self.settings = settings.validate()
        self.shadow, self.kin = shadow, kin
        # Joint states come at 100+ Hz: a node of its own, spun by one thread, receives every
        # one; on the executor node's multi-threaded executor about a quarter arrived, with
        # gaps of up to 0.7 s (measured on sim_driver at 120 Hz)
        self.node = rclpy.create_node(f'{node.get_name()}_robot', namespace=node.get_namespace(),
                                      context=node.context)
        self._spinner = SingleThreadedExecutor(context=node.context)
        self._spinner.add_node(self.node)
        self._spin_thread = threading.Thread(target=self._spin, daemon=True,
                                             name='ros_robot_feedback')
        node = self.node
        self._stopping = stopping or (lambda: False)
        self.arm_names = tuple(ARM_JOINTS)
        self._cond = threading.Condition()
        self._joint = None
        self._count = 0
        self._tracked = None       # (stamp s, (4, 4))
        self._stream = None
        self._commanded = None     # (7,) the arm's last commanded goal
        self._q_open = None
        self._missing_names = None
        self._received = None      # monotonic time of the last joint state
        self._vmax = _velocity_limits(kin)
        self._subs = [
            node.create_subscription(JointState, settings.joint_states_topic, self._on_joints,
                                     qos.FEEDBACK),
            node.create_subscription(PoseStamped, names.OBJECT_POSE, self._on_tracked,
                                     qos.FEEDBACK)]
        self._arm_pub = node.create_publisher(JointTrajectory, settings.arm_command_topic, 10)
        if settings.hand_command == 'trajectory':
            self._hand_pub = node.create_publisher(JointTrajectory, settings.hand_command_topic, 10)
        else:
            self._hand_pub = node.create_publisher(Float64MultiArray, settings.hand_forward_topic,
                                                   10)
        self._place = node.create_client(Trigger, settings.place_service) \
            if settings.place_service else None
        # FollowJointTrajectory clients; which interface a try uses is decided at its start
        self._arm_action = self._hand_action = None
        if settings.trajectory_interface != 'topic':
            from graspq_nodes.trajectory_action import TrajectoryActionClient
            self._arm_action = TrajectoryActionClient(node, self._spinner, settings.arm_action,
                                                      self._notify)
            if settings.hand_command == 'trajectory':
                self._hand_action = TrajectoryActionClient(node, self._spinner,
                                                           settings.hand_action, self._notify)
        self._arm_goal = self._hand_goal = None      # SentGoal of the last goals sent
        self._via_action = {'arm': False, 'hand': False}
        self._spin_thread.start()

    def _spin(self):
        try:
            self._spinner.spin()
        except Exception:  # noqa: BLE001 - shut down under it; the protocol sees no feedback
            pass

    def _notify(self):
        with self._cond:
            self._cond.notify_all()

    def _choose_interface(self):
        """At the start of a try: the action of each controller whose server is up
        (``auto``), required (``action``), or the topics."""
        mode = self.settings.trajectory_interface
        if mode == 'topic':
            return
        chosen = {}
        for which, client in (('arm', self._arm_action), ('hand', self._hand_action)):
            if client is None:
                chosen[which] = False
                continue
            ready = client.ready()
            if mode == 'action' and not ready:
                end = time.monotonic() + float(self.settings.feedback_timeout)
                while not ready and time.monotonic() < end:
                    time.sleep(0.05)
                    ready = client.ready()
                if not ready:
                    raise RobotFault('robot_timeout', f'{client.name} is not available '
                                     "(trajectory_interface 'action')")
            chosen[which] = ready
        if chosen != self._via_action:
            self.node.get_logger().info(', '.join(
                f'{which}: ' + ((self._arm_action if which == 'arm' else self._hand_action).name
                                if via else 'topic') for which, via in chosen.items()))
        self._via_action = chosen

    def _goal_fault(self, goal):
        from graspq_nodes.trajectory_action import fault_of
        fault = fault_of(goal)
        if fault is not None:
            raise RobotFault(*fault)

    def close(self):
        """Stop receiving and destroy the robot's node (the executor node lives on)."""
        for client in (self._arm_action, self._hand_action):
            if client is not None:
                client.destroy()
        self._spinner.shutdown()
        self._spin_thread.join(5.0)
        self.node.destroy_node()

    @property
    def cfg(self):
        return self.shadow.cfg

    @property
    def obj(self):
        return self.shadow.obj

    @property
    def hand(self):
        return self.shadow.hand

    @property
    def joint_names(self):
        return tuple(self.shadow.mhand.names)

    # -- feedback --------------------------------------------------------------------------
    def _on_joints(self, msg):
        index = {n: i for i, n in enumerate(msg.name)}
        wanted = self.arm_names + self.joint_names
        missing = [n for n in wanted if n not in index]
        if missing or len(msg.position) != len(msg.name):
            self._missing_names = missing or ['(positions do not match names)']
            return
        position = np.asarray(msg.position, float)
        arm = position[[index[n] for n in self.arm_names]]
        hand = position[[index[n] for n in self.joint_names]]
        if not (np.isfinite(arm).all() and np.isfinite(hand).all()):
            return
        t = Time.from_msg(msg.header.stamp).nanoseconds * 1e-9
        now = time.monotonic()
        if self._received is not None and now - self._received > LATE_FEEDBACK:
            self.node.get_logger().warning(f'joint states {now - self._received:.2f} s apart')
        self._received = now
        with self._cond:
            self._count += 1
            self._joint = _JointSample(t, arm, hand, self._count)
            stream = self._stream
            if stream is not None and t >= stream['next']:
                stream['next'] = t + stream['period']
                stream['samples'].append((t, arm, hand, self._tracked))
            self._cond.notify_all()

    def _on_tracked(self, msg):
        if msg.header.frame_id != 'world':
            return
        pose = Pose(np.array([msg.pose.position.x, msg.pose.position.y, msg.pose.position.z]),
                    np.array([msg.pose.orientation.x, msg.pose.orientation.y,
                              msg.pose.orientation.z, msg.pose.orientation.w]), 'world')
        if not np.isfinite(pose.position).all():
            return
        with self._cond:
            self._tracked = (Time.from_msg(msg.header.stamp).nanoseconds * 1e-9, pose.matrix())
            self._cond.notify_all()

    def _await(self, done, deadline=None, what='the motion'):
        """Block until ``done(sample)`` holds for a new joint state; RobotFault when joint states
        stop for ``feedback_timeout`` s or the robot's clock passes ``deadline``."""
        timeout = float(self.settings.feedback_timeout)
        with self._cond:
            seen = -1
            while True:
                sample = self._joint
                if sample is not None and sample.count != seen:
                    if done(sample):
                        return sample
                    if deadline is not None and sample.t > deadline:
                        raise RobotFault('robot_timeout', f'{what} did not complete by its '
                                         f'deadline ({self.settings.motion_timeout:g} s late)')
                    seen = sample.count
                fresh = self._cond.wait_for(
                    lambda seen=seen: self._stopping() or (self._joint is not None
                                                           and self._joint.count != seen),
                    timeout)
                if self._stopping():
                    raise RobotFault('robot_timeout', 'the node is shutting down')
                if not fresh:
                    names = self._missing_names
                    extra = f' (joint states lack {", ".join(names[:3])})' if names else ''
                    raise RobotFault('robot_timeout', f'no joint states on '
                                     f'{self.settings.joint_states_topic} for {timeout:g} s '
                                     f'during {what}{extra}')

    def _latest(self):
        sample = self._joint
        return sample if sample is not None else self._await(lambda s: True, what='feedback')

    # -- time ------------------------------------------------------------------------------
    @property
    def clock(self):
        return self._latest().t

    def wait(self, seconds):
        end = self.clock + float(seconds)
        self._await(lambda s: s.t >= end - 1e-9, what='waiting')

    # -- the scene -------------------------------------------------------------------------
    def expected_object_pose(self, orientation_id):
        return self.shadow.resting_pose(orientation_id)

    def start_try(self, orientation_id, q_open):
        self._q_open = np.asarray(q_open, float)
        self._choose_interface()
        # the object may be anywhere (or out of sight) until it is placed
        self.move_joints(np.asarray(self.cfg.arm.initial_joints, float), track=False)
        self.set_hand(q_open)
        if self._place is not None:
            self._call_place()
        self.wait(float(self.cfg.protocol.settle_time))
        pose = self._fresh_pose(self.clock)
        if pose is None:
            raise RobotFault('no_pose_estimate', 'no tracked pose of the object after it was '
                             f'placed ({self.settings.tracking_timeout:g} s)')
        return pose

    def _call_place(self):
        wait = float(self.settings.motion_timeout) + float(self.settings.feedback_timeout)
        if not self._place.wait_for_service(timeout_sec=wait):
            raise RobotFault('robot_timeout', f'{self.settings.place_service} is not available')
        done = threading.Event()
        future = self._place.call_async(Trigger.Request())
        future.add_done_callback(lambda f: done.set())
        if not done.wait(wait + 10.0) or future.result() is None:
            future.cancel()
            raise RobotFault('robot_timeout', f'{self.settings.place_service} did not answer')
        if not future.result().success:
            raise RobotFault('motion_refused', f'{self.settings.place_service}: '
                             f'{future.result().message[:120]}')

    def _fresh_pose(self, after):
        """The first tracked pose stamped at or after ``after`` (robot clock), or None."""
        with self._cond:
            ok = self._cond.wait_for(
                lambda: self._stopping() or (self._tracked is not None
                                             and self._tracked[0] >= after - 1e-9),
                float(self.settings.tracking_timeout) + float(self.settings.feedback_timeout))
            return self._tracked[1].copy() if ok and not self._stopping() else None

    def object_pose(self):
        tracked = self._tracked
        now = self.clock
        if tracked is None or now - tracked[0] > float(self.settings.tracking_timeout):
            age = 'none' if tracked is None else f'{now - tracked[0]:.2f} s old'
            raise RobotFault('robot_timeout', f'tracking lost: the latest object pose is {age}')
        return tracked[1].copy()

    def estimate_object_pose(self, true_pose, rng):
        return self._fresh_pose(self.clock)

    # -- arm -------------------------------------------------------------------------------
    def check_feasible(self, grasp, preshape, lift=0.0):
        self._sync_shadow()
        return feasible(self.shadow, self.kin, grasp, preshape, lift=lift)

    def move_joints(self, q, track=True):
        """A free-space move to ``q`` (7,): straight in joint space when the swept robot stays
        clear of the object and the table in the shadow world, else through poses raised
        :data:`VIA_HEIGHT` above the start and / or the goal (the ``sim`` backend teleports
        here; a real arm has to get there)."""
        q = np.asarray(q, float)
        start = self._latest().arm
        points = self._free_path(start, q)
        times, t, previous = [], 0.0, start
        for p in points:
            t += max(float(np.max(np.abs(p - previous) / (self.settings.velocity_scale
                                                         * self._vmax))), MIN_MOVE)
            times.append(t)
            previous = p
        self._follow(points, times, 'the free-space move', track=track)
        self.wait(AFTER_MOVE)

    def _free_path(self, start, goal):
        """Joint waypoints from ``start`` to ``goal`` (the last one) whose straight segments keep
        the robot clear; RobotFault('motion_refused') when none of the detours is."""
        self._sync_shadow()
        raised = {}

        def up(which):
            if which not in raised:   # IK only when the straight path is blocked
                raised[which] = self._raised(start if which == 'start' else goal)
            return raised[which]

        try:
            for detour in ((), ('goal',), ('start',), ('start', 'goal')):
                via = [up(which) for which in detour]
                if any(v is None for v in via):
                    continue
                points = via + [goal]
                legs = zip([start] + points[:-1], points)
                if all(self._segment_clear(a, b) for a, b in legs):
                    return points
        finally:
            self._sync_shadow()
        raise RobotFault('motion_refused', 'no free-space path clear of the object and the '
                         'table (straight, or through poses raised '
                         f'{VIA_HEIGHT * 100:.0f} cm)')

    def _raised(self, q):
        target = translate_z(VIA_HEIGHT) @ self.kin.fk(q)
        solution, ok, _ = self.kin.solve(target, q)
        return np.asarray(solution, float) if ok else None

    def _segment_clear(self, a, b):
        """The straight joint segment ``a`` -> ``b`` keeps the robot clear; a segment that starts
        in contact (the hand just opened around the object) may leave it, not come back."""
        n = max(int(np.ceil(np.max(np.abs(b - a)) / PATH_STEP)), 1)
        leaving = True
        for s in np.linspace(0.0, 1.0, n + 1):
            self.shadow.set_arm((1 - s) * a + s * b, teleport_hand=True)
            blocked = self.shadow.robot_touches(self.shadow.object_body, PATH_CLEARANCE) or \
                self.shadow.robot_touches(self.shadow.table, -TABLE_PENETRATION)
            if blocked and not leaving:
                return False
            leaving = leaving and blocked
        return True

    def move_line(self, start, goal, duration, watch=None, seed=None):
        """As :meth:`Robot.move_line`, timed by ``duration`` (s); the IK starts from ``seed``
        (7,) (default: the measured joints). ``watch(i)`` is called at every joint state."""
        seed = self._latest().arm if seed is None else np.asarray(seed, float)
        waypoints, ok = self.kin.line(start, goal, seed, float(self.cfg.arm.waypoint_spacing))
        waypoints = np.atleast_2d(waypoints)
        times = (np.arange(len(waypoints)) + 1) / len(waypoints) * max(float(duration), MIN_MOVE)
        self._follow(list(waypoints), list(times), 'the straight-line move', watch)
        return ok

    def _follow(self, points, times, what, watch=None, track=True):
        start = self._latest()
        self._check_motion(start.arm, points, times)
        msg = JointTrajectory(joint_names=list(self.arm_names))
        for q, t in zip(points, times):
            q = np.clip(np.asarray(q, float), self.kin.arm_lower, self.kin.arm_upper)
            msg.points.append(JointTrajectoryPoint(
                positions=[float(v) for v in q],
                time_from_start=Duration(seconds=float(t)).to_msg()))
        goal = np.clip(np.asarray(points[-1], float), self.kin.arm_lower, self.kin.arm_upper)
        self._commanded = goal
        end = start.t + float(times[-1])
        deadline = end + float(self.settings.motion_timeout)
        tol = float(self.settings.joint_tolerance)
        sent = None
        if self._via_action['arm']:
            # the controller judges arrival by the same tolerance, by the planned end +
            # motion_timeout; its verdict may take a joint-state period or two to come back
            sent = self._arm_action.send(
                msg, what, goal_tolerance=dict.fromkeys(self.arm_names, tol),
                goal_time_tolerance=float(self.settings.motion_timeout))
            self._arm_goal = sent
            deadline += float(self.settings.feedback_timeout)
        else:
            self._arm_pub.publish(msg)

        def there(s):
            if sent is not None:
                self._goal_fault(sent)
                if sent.status != 'succeeded':
                    return False
            return s.t >= end and bool(np.all(np.abs(s.arm - goal) <= tol))

        if watch is None:
            arrived = self._await(there, deadline, what)
        else:
            i = 0
            while True:
                arrived = self._await(lambda s, c=self._count: s.count > c, deadline, what)
                if there(arrived):
                    break
                watch(4 * i)   # the steps call their checks on every 4th index
                i += 1
        # what follows a motion asks where the object is now: a pose tracked while the hand
        # was still moving lags it by the tracker's period (2 cm at the lift's 15 cm/s)
        if track and self._fresh_pose(arrived.t) is None:
            raise RobotFault('robot_timeout', 'tracking lost: no object pose after '
                             f'{what} ({self.settings.tracking_timeout:g} s)')

    def _check_motion(self, q0, points, times):
        previous, t_prev = np.asarray(q0, float), 0.0
        for q, t in zip(points, times):
            q = np.asarray(q, float)
            if (q < self.kin.arm_lower - 1e-6).any() or (q > self.kin.arm_upper + 1e-6).any():
                raise RobotFault('motion_refused', 'a waypoint is outside the joint limits')
            speed = np.abs(q - previous) / max(t - t_prev, 1e-6)
            if (speed > self._vmax * 1.001).any():
                j = int(np.argmax(speed / self._vmax))
                raise RobotFault('motion_refused', f'{self.arm_names[j]} would move at '
                                 f'{speed[j]:.2f} rad/s, over its limit {self._vmax[j]:.2f}')
            p = self.kin.fk(q)[:3, 3]
            if (p < np.asarray(self.settings.hand_workspace_min)).any() or \
                    (p > np.asarray(self.settings.hand_workspace_max)).any():
                raise RobotFault('motion_refused', f'the hand base would leave the workspace '
                                 f'box at {np.round(p, 3).tolist()}')
            previous, t_prev = q, t

    def hand_pose(self):
        return self.kin.fk(self._latest().arm)

    def hand_target(self):
        q = self._commanded if self._commanded is not None else self._latest().arm
        return self.kin.fk(q)

    def arm_joints(self):
        return self._latest().arm.copy()

    def touches(self, what, distance=0.0, hand_only=False):
        if hand_only:   # the held check (the protocol's only hand-only question)
            distance = float(distance) + float(self.settings.held_margin)
        self._sync_shadow()
        body = {'object': self.shadow.object_body, 'table': self.shadow.table}[what]
        return self.shadow.robot_touches(body, distance, hand_only)

    def _sync_shadow(self, world_from_object=None):
        """The shadow world as the robot is now: measured joints, the tracked object pose."""
        sample = self._latest()
        self.shadow.set_arm(sample.arm, teleport_hand=True)
        self.shadow.mhand.reset(sample.hand)
        pose = world_from_object if world_from_object is not None else \
            (self._tracked[1] if self._tracked is not None else None)
        if pose is not None:
            self.shadow.set_object_pose(pose)

    def halt(self):
        try:
            sample = self._joint
            if sample is not None:
                msg = JointTrajectory(joint_names=list(self.arm_names))
                msg.points.append(JointTrajectoryPoint(
                    positions=[float(v) for v in sample.arm],
                    time_from_start=Duration(seconds=MIN_MOVE).to_msg()))
                if self._via_action['arm']:   # preempts the goal that failed or timed out
                    self._arm_goal = self._arm_action.send(msg, 'the stop')
                else:
                    self._arm_pub.publish(msg)
                self._commanded = sample.arm.copy()
            q_open = self._q_open if self._q_open is not None else self.shadow.mhand.lower
            self._command_hand(q_open, np.full(len(q_open), 4.0 * self.shadow.mhand.hold_torque))
        except Exception:  # noqa: BLE001 - a halt after a fault must not raise
            pass

    # -- hand ------------------------------------------------------------------------------
    def open_configuration(self, preshape):
        return self.shadow.mhand.configuration(preshape)

    def _command_hand(self, targets, forces):
        names = list(self.joint_names)
        # measured positions a hair past a limit (the simulation's, a real encoder's) would
        # make the controller refuse the whole command
        mh = self.shadow.mhand
        targets = np.clip(np.asarray(targets, float), mh.lower, mh.upper)
        if self.settings.hand_command == 'forward':
            self._hand_pub.publish(Float64MultiArray(data=[float(v) for v in targets]))
            return
        msg = JointTrajectory(joint_names=names)
        msg.points.append(JointTrajectoryPoint(positions=[float(v) for v in targets],
                                               effort=[float(f) for f in forces]))
        if self._via_action['hand']:
            # each command preempts the last, as the closing rule's topic commands replace
            # theirs; only the latest goal's end matters
            self._hand_goal = self._hand_action.send(msg, 'the hand command')
        else:
            self._hand_pub.publish(msg)

    def _hand_fault(self):
        """RobotFault when the hand's latest goal was rejected, aborted or cancelled."""
        if self._via_action['hand']:
            self._goal_fault(self._hand_goal)

    def set_hand(self, q):
        q = np.asarray(q, float)
        self._command_hand(q, np.full(len(q), 4.0 * self.shadow.mhand.hold_torque))
        end = self.clock + max(float(self.cfg.protocol.open_time), MIN_MOVE)
        tol = float(self.settings.joint_tolerance)
        # a hand blocked on its way open is not a fault: the try goes on from where it is
        self._await(lambda s: s.t >= end or np.all(np.abs(s.hand - q) <= tol), what='the hand')
        self._hand_fault()

    def close_hand(self, q_open, max_time):
        settings = ClosureSettings.from_config(self.cfg)
        period = self._period()
        settings.settle_steps = max(int(round(settings.settle_steps * settings.dt / period)), 1)
        settings.dt = period
        settings.max_time = float(max_time)
        remote = _RemoteHand(self, period)
        steps, info = close_hand(remote, self._latest().hand, settings)
        keep_squeezing(remote, info)
        info['steps'] = steps
        # the grasp is read with the object where it is after the closing, not where it was
        # tracked while the fingers were still moving it
        if self._fresh_pose(self.clock) is None:
            raise RobotFault('robot_timeout', 'tracking lost: no object pose after the closing')
        return info

    def _period(self):
        """s between joint states (the rate the closing rule runs at), from the next few."""
        first = self._latest()
        last = self._await(lambda s: s.count >= first.count + 5, what='feedback')
        return max((last.t - first.t) / max(last.count - first.count, 1), 1e-4)

    def open_hand(self, q_open, seconds):
        q_open = np.asarray(q_open, float)
        self._command_hand(q_open, np.full(len(q_open), 4.0 * self.shadow.mhand.hold_torque))
        self.wait(seconds)

    def hand_joints(self):
        return self._latest().hand.copy()

    def grasp_state(self, world_from_object):
        self._sync_shadow(world_from_object)
        import pybullet as pb
        pb.performCollisionDetection(physicsClientId=self.shadow.client)
        return read_grasp(self.shadow, world_from_object, ClosureSettings.from_config(self.cfg))

    # -- the try's time series -------------------------------------------------------------
    def start_stream(self, rate, rng):
        stream = {'tracked_poses': [], 'true_object_poses': [], 'hand_poses': [],
                  'joint_states': []}
        with self._cond:
            self._stream = {'period': 1.0 / float(rate), 'next': -np.inf, 'samples': [],
                            'out': stream}
        return stream

    def stop_stream(self):
        """Turn the samples into the stream's fields: tracked poses as received, hand poses by
        the URDF's forward kinematics of the measured arm joints, the hand joints. The true
        object pose is unknown on a real robot: that field stays empty."""
        with self._cond:
            recorded, self._stream = self._stream, None
        if recorded is None:
            return
        out = recorded['out']
        for t, arm, hand, tracked in recorded['samples']:
            if tracked is not None:
                out['tracked_poses'].append((t, Pose.from_matrix(tracked[1])))
            out['hand_poses'].append((t, Pose.from_matrix(self.kin.fk(arm))))
            out['joint_states'].append((t, self.joint_names, hand))


class _RemoteHand:
    """The hand behind its controller, shaped like the hand body the closing rule drives: the
    model's constants, commands published, one step = one joint state."""

    def __init__(self, robot, period):
        self._robot = robot
        model = robot.shadow.mhand
        for name in ('names', 'motors', 'hold_torque', 'speed', 'upper', 'lower'):
            setattr(self, name, getattr(model, name))
        # A command shows in the joint states a round trip later; meanwhile the target runs
        # ahead by the closing speed: without that margin every joint looks blocked at once.
        ratio = max((abs(float(r)) for m in model.motors for stage in m['stages']
                     for r in stage['drive'].values()), default=1.0)
        self.lag_tol = float(model.lag_tol) + COMMAND_LATENCY_PERIODS * period * \
            float(model.speed) * ratio

        self.moving = Headway(max(int(np.ceil(HEADWAY_WINDOW / period)), 1))

    def command(self, targets, forces):
        self._robot._command_hand(targets, forces)

    def step(self):
        count = self._robot._latest().count
        self._robot._await(lambda s: s.count > count, what='closing')
        self._robot._hand_fault()

    def positions(self):
        return self._robot._latest().hand.copy()


def _velocity_limits(kin):
    import pybullet as pb
    limits = np.array([pb.getJointInfo(kin.body, j, physicsClientId=kin.client)[11]
                       for j in kin.arm_ids], float)
    # a URDF without velocity limits: 1 rad/s, a cautious speed for any industrial arm
    return np.where(limits > 0, limits, 1.0)



#: The executor parameters of the ros backend: RosRobotSettings field -> its description.
PARAMETERS = {
    'joint_states_topic': 'sensor_msgs/JointState of arm and hand',
    'arm_command_topic': "the arm's joint_trajectory_controller command topic "
                         '(trajectory_msgs/JointTrajectory)',
    'hand_command': "'trajectory' (JointTrajectory, effort = torque limit) or 'forward' "
                    '(Float64MultiArray of positions)',
    'hand_command_topic': "the hand's JointTrajectory command topic",
    'trajectory_interface': "'auto' (control_msgs/action/FollowJointTrajectory when the arm's "
                            "action server is up at the start of a try, else the topics), "
                            "'action' or 'topic'",
    'arm_action': "the arm's FollowJointTrajectory action (joint_trajectory_controller's)",
    'hand_action': "the hand's FollowJointTrajectory action (hand_command 'trajectory')",
    'hand_forward_topic': "the hand's forward command topic",
    'place_service': "std_srvs/Trigger that puts the object in its resting pose before each try "
                     "('' = none: the object rests on the table when the goal arrives)",
    'feedback_timeout': 's without joint states that end a try',
    'motion_timeout': 's a motion may take beyond its planned duration',
    'tracking_timeout': 's after which the tracked pose counts as lost',
    'joint_tolerance': 'rad, a joint this close to its goal arrived',
    'velocity_scale': 'share of the URDF velocity limits for free-space moves',
    'held_margin': 'm added to the distance within which a lifted object still touches the hand '
                   '(model error)',
    'hand_workspace_min': 'box the hand base stays in, lower corner in world, m',
    'hand_workspace_max': 'box the hand base stays in, upper corner in world, m',
}


def declare_settings(node):
    """Declare the ros backend's parameters (:data:`PARAMETERS`, read-only) on ``node``;
    returns RosRobotSettings."""
    from graspq_nodes.spin import declare
    defaults = RosRobotSettings()
    values = {}
    for name, description in PARAMETERS.items():
        default = getattr(defaults, name)
        value = declare(node, name, list(default) if isinstance(default, tuple) else default,
                        f'ros backend: {description}', read_only=True)
        values[name] = tuple(value) if isinstance(default, tuple) else value
    return RosRobotSettings(**values).validate()
