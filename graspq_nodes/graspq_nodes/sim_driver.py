"""sim_driver: graspq's pybullet arm + hand + object behind ros2_control-style interfaces.

What it is: a simulated robot driver, the stand-in for a robot's ros2_control stack (mock
hardware, a Gazebo bridge). It owns one :class:`graspq_core.simulation.world.World` (the KUKA iiwa
with the hand on its flange, the table, the free object; ``object_id``, ``variant``, ``hand``
resolved under the file policy as by the grasp_executor) and runs a control loop: every tick
takes ``k = max(1, round(1 / (control_rate_hz * world.dt)))`` physics steps (the world's steps:
the object's weight and disturbance applied before each, as everywhere in graspq), then publishes.
A client commands the robot through these topics only (the executor's ``RosRobot``).

Interfaces (names as given by the parameters; the defaults are the ros2_control ones):

* publishes ``sensor_msgs/JointState`` on ``joint_states_topic`` (``/joint_states``) every tick:
  the 7 arm joints (``lbr_iiwa_joint_1`` .. ``_7``) then the hand joints (the hand model's order);
  position, velocity (the arm: the commanded trajectory's velocity), effort (the hand: the
  applied motor torque; the kinematic arm: 0).
* publishes ``rosgraph_msgs/Clock`` on ``clock_topic`` (``/clock``) every tick.
* publishes ``geometry_msgs/PoseStamped``, the true object pose (frame ``world``), on
  ``sim/object_pose_true`` in the node's namespace (``/graspq/sim/object_pose_true`` in the suite;
  the object_tracker turns it into the noisy ``object_pose``) at ``truth_rate_hz`` of driver time.
* subscribes ``trajectory_msgs/JointTrajectory`` on ``arm_command_topic``
  (``/arm_controller/joint_trajectory``), joint_trajectory_controller style: all 7 arm joints in
  any order; a new trajectory replaces the current one and starts at reception (or at
  ``header.stamp`` when that is in the future) from the current joint positions; positions are
  interpolated linearly in time between the points (``time_from_start``); a first point at time
  0 is a jump to it; no points = stop and hold. A trajectory with wrong names, a point of the
  wrong length, non-finite values, positions outside the URDF limits or times that do not
  increase is rejected as a whole (error logged, the current motion goes on). Velocities and
  accelerations are checked but not used. The arm is kinematic: every physics step its joints
  are set (``World.set_arm``) and the mount constraint pulls the hand along.
* subscribes ``trajectory_msgs/JointTrajectory`` on ``hand_command_topic``
  (``/hand_controller/joint_trajectory``): some or all hand joints (the others keep their
  command); positions are the targets of a torque-limited position motor per joint
  (``MountedHand.command``, the motor of graspq's closing model), ``effort`` (when given) its
  torque limit per joint, N m, else the hand's hold torque. One point at time 0 applies at once;
  otherwise the targets are interpolated in time from the current targets like the arm.
* subscribes ``std_msgs/Float64MultiArray`` on ``hand_forward_topic``
  (``/hand_controller/commands``): targets for every hand joint (forward_command_controller
  style), hold torque; it replaces any hand trajectory.
* service ``std_srvs/Trigger`` ``~/place_object``: the operator puts the object back in stable
  pose ``orientation_id`` as ``SimRobot.start_try`` does (the whole simulation restored to that
  pose's rest state, the robot put back where it is commanded, so it does not jump); the answer
  comes after ``protocol.settle_time`` of driver time, simulated by the control loop, and gives
  the pose.

Clock: the driver's time is the simulation's, ``t0 + world.sim_time``, with ``t0`` chosen so that
it equals the wall time when the control loop starts. Every message is stamped with it; nodes with
``use_sim_time`` follow ``/clock``. The control loop (a thread of its own) ticks every
``k * dt / real_time_factor`` s of wall time; when the machine cannot keep up, the simulation
slows down (a warning past 0.25 s late). One lock serialises everything that touches pybullet
(ticks, commands, placing).

Parameters: see ``ros2 param describe``; all read-only except ``orientation_id`` and
``publish_joint_states`` (fault injection: while false the driver simulates but publishes no
joint states). Bad values stop the node at start-up with status 2.

* publishes the robot's frames robot_state_publisher style (:mod:`graspq_nodes.tf_publishing`):
  the URDF's moving joints on ``/tf`` at ``tf_rate_hz`` of driver time, stamped like the joint
  state they come from; its fixed joints and ``world`` <- ``lbr_iiwa_link_0`` (identity: the
  arm stands on the world origin) on ``/tf_static``; the URDF on ``/robot_description``
  (both latched).

* serves ``control_msgs/action/FollowJointTrajectory`` on ``arm_action``
  (``/arm_controller/follow_joint_trajectory``) and ``hand_action``
  (``/hand_controller/follow_joint_trajectory``) as joint_trajectory_controller does
  (:mod:`graspq_nodes.trajectory_action`): invalid goals rejected, a new goal preempts the
  running one, path and goal tolerances checked against the measured joints, cancel stops where
  it is. ``trajectory_fault`` injects faults into the arm's goals: ``reject``, ``abort``
  (halfway), ``stall`` (the arm stays put; the goal tolerance is then violated).

Missing: no controller_manager services.
"""

import threading
import time

from geometry_msgs.msg import PoseStamped
import numpy as np
import pybullet as pb
from rcl_interfaces.msg import SetParametersResult
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.time import Time
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory

from graspq_core.errors import InputError
from graspq_core.types import Pose
from graspq_nodes import names, qos
from graspq_nodes import validation as check
from graspq_nodes.conversions import pose_to_msg
from graspq_nodes.guard import GuardedNode
from graspq_nodes.spin import declare, run

#: Points per trajectory and its longest duration (s) accepted.
MAX_POINTS = 10_000
MAX_DURATION = 3600.0
#: Largest hand torque limit accepted, N m.
MAX_EFFORT = 1000.0
#: rad a position may lie outside the URDF limits (rounding of a client's conversions).
LIMIT_TOL = 1e-9
#: /clock: reliable (matches reliable and best-effort subscribers, as rclpy's time source), last 1.
CLOCK_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST,
                       depth=1)


#: Values of the trajectory_fault parameter (fault injection for the arm's action).
TRAJECTORY_FAULTS = ('', 'reject', 'abort', 'stall')
#: s between control ticks past which the driver says it is late
LATE_TICK = 0.25

class Segments:
    """A piecewise-linear trajectory: ``points`` (m, n) reached at ``times`` (m,), driver (sim)
    seconds; before the first time it holds the first point, after the last the last."""

    def __init__(self, times, points, efforts=None):
        self.times = np.asarray(times, float)
        self.points = np.asarray(points, float)
        self.efforts = None if efforts is None else np.asarray(efforts, float)

    @property
    def end(self):
        return float(self.times[-1])

    def sample(self, t):
        """(positions (n,), velocities (n,), index of the point being approached) at ``t``."""
        times, points = self.times, self.points
        if t >= times[-1]:
            return points[-1].copy(), np.zeros(points.shape[1]), len(times) - 1
        if t <= times[0]:
            return points[0].copy(), np.zeros(points.shape[1]), 0
        i = int(np.searchsorted(times, t, side='right'))   # times[i-1] <= t < times[i]
        span = times[i] - times[i - 1]
        slope = (points[i] - points[i - 1]) / span
        return points[i - 1] + (t - times[i - 1]) * slope, slope, i


def _seconds(duration):
    return float(duration.sec) + 1e-9 * float(duration.nanosec)


def parse_trajectory(msg, index, lower, upper, what, need_all, efforts=False):
    """Check a JointTrajectory against the joints ``index`` (name -> column) and their limits.

    Returns (columns (n,) int, times (m,) s from start, positions (m, n), efforts (m, n) or None);
    raises InputError naming the first problem.
    """
    joint_names = list(msg.joint_names)
    if len(set(joint_names)) != len(joint_names):
        raise InputError(f'{what}: joint_names has duplicates')
    unknown = [n for n in joint_names if n not in index]
    if unknown:
        raise InputError(f'{what}: unknown joint {unknown[0][:60]!r} (joints: '
                         f'{", ".join(index)})')
    if need_all and len(joint_names) != len(index):
        missing = [n for n in index if n not in joint_names]
        raise InputError(f'{what}: every joint is required; missing {", ".join(missing)}')
    if not joint_names:
        raise InputError(f'{what}: no joint_names')
    check.count(len(msg.points), MAX_POINTS, f'{what} points')
    cols = np.array([index[n] for n in joint_names], dtype=int)
    n = len(cols)
    times, positions, limits = [], [], []
    for k, point in enumerate(msg.points):
        q = np.array(point.positions, dtype=float)
        if q.shape != (n,):
            raise InputError(f'{what}: point {k} has {len(q)} positions for {n} joints')
        for field in ('velocities', 'accelerations', 'effort'):
            values = np.array(getattr(point, field), dtype=float)
            if len(values) not in (0, n):
                raise InputError(f'{what}: point {k} has {len(values)} {field} for {n} joints')
            if not np.isfinite(values).all():
                raise InputError(f'{what}: point {k}: {field} not finite')
        if not np.isfinite(q).all():
            raise InputError(f'{what}: point {k}: positions not finite')
        outside = (q < lower[cols] - LIMIT_TOL) | (q > upper[cols] + LIMIT_TOL)
        if outside.any():
            j = int(np.argmax(outside))
            raise InputError(f'{what}: point {k}: {joint_names[j]} = {q[j]:.6g} outside its '
                             f'limits [{lower[cols][j]:.6g}, {upper[cols][j]:.6g}]')
        t = _seconds(point.time_from_start)
        if not 0.0 <= t <= MAX_DURATION:
            raise InputError(f'{what}: point {k}: time_from_start {t:g} s not in '
                             f'[0, {MAX_DURATION:g}]')
        if times and t <= times[-1]:
            raise InputError(f'{what}: point {k}: time_from_start {t:g} s does not increase')
        if efforts:
            e = np.array(point.effort, dtype=float)
            if len(e) and not ((e >= 0) & (e <= MAX_EFFORT)).all():
                raise InputError(f'{what}: point {k}: effort (torque limit) not in '
                                 f'[0, {MAX_EFFORT:g}] N m')
            limits.append(e if len(e) else None)
        times.append(t)
        positions.append(q)
    return cols, np.array(times), np.array(positions).reshape(len(times), n), limits


class _HandMotion:
    """A hand trajectory over some joints; ``mask`` drops the joints a later command took."""

    def __init__(self, cols, segments):
        self.cols = cols
        self.segments = segments
        self.mask = np.ones(len(cols), dtype=bool)


class SimDriver(GuardedNode):
    """The simulated robot behind joint states, joint trajectories and a clock."""

    #: what a test or an operator switches while the driver runs (checked in _on_parameters)
    WRITABLE_PARAMETERS = frozenset({'orientation_id', 'publish_joint_states',
                                     'trajectory_fault'})

    def __init__(self, **kwargs):
        super().__init__('sim_driver', **kwargs)
        ro = {'read_only': True}
        object_id = declare(self, 'object_id', 'bottle', 'object on the table (a built-in, or a '
                            'mesh in data_dirs)', **ro)
        hand = declare(self, 'hand', 'barrett', 'hand on the arm (a built-in, or a hand folder '
                       'in data_dirs)', **ro)
        variant = declare(self, 'variant', 'light', "object mass variant: 'light' or 'heavy'",
                          **ro)
        self._orientation = declare(self, 'orientation_id', 0,
                                    'stable pose place_object puts the object in (may change at '
                                    'run time)')
        rate = declare(self, 'control_rate_hz', 120.0,
                       'control loop rate, Hz of driver time: each tick takes '
                       'max(1, round(1 / (rate * dt))) physics steps, then publishes', **ro)
        self._rtf = declare(self, 'real_time_factor', 1.0,
                            'driver seconds per wall second the loop aims at (a slow tick slows '
                            'it down)', **ro)
        topics = {
            'joint_states_topic': ('/joint_states', 'sensor_msgs/JointState out'),
            'arm_command_topic': ('/arm_controller/joint_trajectory',
                                  'trajectory_msgs/JointTrajectory in, the 7 arm joints'),
            'hand_command_topic': ('/hand_controller/joint_trajectory',
                                   'trajectory_msgs/JointTrajectory in, hand joints (effort = '
                                   'torque limits, N m)'),
            'hand_forward_topic': ('/hand_controller/commands',
                                   'std_msgs/Float64MultiArray in, every hand joint target'),
            'clock_topic': ('/clock', 'rosgraph_msgs/Clock out, the driver time'),
        }
        topic = {k: declare(self, k, default, description, **ro)
                 for k, (default, description) in topics.items()}
        truth_rate = declare(self, 'truth_rate_hz', 20.0,
                             f'rate of the true object pose on {names.OBJECT_POSE_TRUE}, Hz of '
                             'driver time', **ro)
        tf_rate = declare(self, 'tf_rate_hz', 30.0,
                          'rate of the robot\'s moving frames on /tf (robot_state_publisher '
                          'style, from the URDF and the joint states), Hz of driver time; 0 = '
                          'no /tf, /tf_static or /robot_description', **ro)
        frame_prefix = declare(self, 'frame_prefix', '', 'prepended to the URDF link names on '
                               '/tf (robot_state_publisher\'s parameter)', **ro)
        serve = declare(self, 'follow_joint_trajectory', True,
                        'serve control_msgs/action/FollowJointTrajectory for the arm and the '
                        'hand (arm_action, hand_action), as joint_trajectory_controller does',
                        **ro)
        actions = {'arm': declare(self, 'arm_action', '/arm_controller/follow_joint_trajectory',
                                  "the arm's FollowJointTrajectory action", **ro),
                   'hand': declare(self, 'hand_action',
                                   '/hand_controller/follow_joint_trajectory',
                                   "the hand's FollowJointTrajectory action (effort = torque "
                                   'limits, N m)', **ro)}
        self._trajectory_fault = declare(self, 'trajectory_fault', '',
                                         "fault injection for the arm's action (may change at "
                                         "run time): '' none, 'reject' every goal, 'abort' each "
                                         "goal halfway, 'stall' (the arm does not move: goal "
                                         'tolerances are violated)')
        self._publish_states = declare(self, 'publish_joint_states', True,
                                       'publish joint states (false: fault injection, the '
                                       'simulation goes on silently)')
        density = declare(self, 'mesh_density', 1000.0, 'kg/m^3 of meshes loaded from data_dirs',
                          **ro)
        self.policy = check.declare_policy(self)
        if not 0 < rate <= 1000 or not 0 < truth_rate <= 1000:
            raise InputError('control_rate_hz and truth_rate_hz must be in (0, 1000]')
        if not 0 <= tf_rate <= 1000:
            raise InputError(f'tf_rate_hz must be in [0, 1000], got {tf_rate}')
        if not 0 < self._rtf <= 100:
            raise InputError(f'real_time_factor must be in (0, 100], got {self._rtf}')
        if variant not in ('light', 'heavy'):
            raise InputError(f"variant must be 'light' or 'heavy', not {variant[:40]!r}")
        if not 0 < density <= 1e5:
            raise InputError('mesh_density must be in (0, 1e5] kg/m^3')
        from rclpy.exceptions import InvalidTopicNameException
        from rclpy.validate_topic_name import validate_topic_name
        for key, value in topic.items():
            try:
                validate_topic_name(value)
            except InvalidTopicNameException as exc:
                raise InputError(f'{key}: {value[:60]!r} is not a topic name ({exc})'
                                 .splitlines()[0]) from None

        self.world = self._create_world(object_id, hand, variant, density)
        try:
            self._setup_robot(rate, truth_rate)
        except BaseException:
            self.world.close()
            raise
        self.add_on_set_parameters_callback(self._on_parameters)
        self._check_fault(self._trajectory_fault)

        self._js_pub = self.create_publisher(JointState, topic['joint_states_topic'], qos.DEFAULT)
        self._clock_pub = self.create_publisher(Clock, topic['clock_topic'], CLOCK_QOS)
        self._truth_pub = self.create_publisher(PoseStamped, names.OBJECT_POSE_TRUE, qos.POSE)
        # the robot's frames as robot_state_publisher gives them from the URDF and the joint
        # states: the arm's base link is the world origin (graspq_core.simulation.world)
        self._tf = None
        self._tf_period = 1.0 / tf_rate if tf_rate > 0 else None
        self._next_tf = 0.0
        if self._tf_period is not None:
            from graspq_nodes.tf_publishing import RobotTfPublisher
            self._tf = RobotTfPublisher(self, 'world', frame_prefix)
            self._tf.set_robot(self.world.urdf_path)
        commands = MutuallyExclusiveCallbackGroup()
        self.guarded_subscription(JointTrajectory, topic['arm_command_topic'], self._on_arm,
                                  qos.DEFAULT, callback_group=commands)
        self.guarded_subscription(JointTrajectory, topic['hand_command_topic'], self._on_hand,
                                  qos.DEFAULT, callback_group=commands)
        self.guarded_subscription(Float64MultiArray, topic['hand_forward_topic'],
                                  self._on_hand_forward, qos.DEFAULT, callback_group=commands)
        self.guarded_service(Trigger, '~/place_object', self._place_object,
                             callback_group=MutuallyExclusiveCallbackGroup())
        self._servers = self._serve_actions(actions) if serve else None
        # the driver's clock reads the wall time when the loop starts
        self._t0_ns = time.time_ns() - int(round(self.world.sim_time * 1e9))
        # The control loop is a thread of its own, not an rclpy timer: on the multi-threaded
        # executor, with commands arriving at 120 Hz, the timer fired up to 1.8 s late
        # (0.3-1.8 s stalls, 24 in 60 s) on an idle 2-core machine; a loop on a monotonic
        # schedule keeps the period
        self._period = self._k * self.world.dt / self._rtf
        self._loop_stop = threading.Event()
        self._loop = threading.Thread(target=self._control_loop, daemon=True,
                                      name='sim_driver_control')
        self._loop.start()
        self.get_logger().info(
            f'{self.world.obj.id} ({variant}) + {hand}: {self._k} steps of '
            f'{self.world.dt * 1e3:.3g} ms per tick, '
            f'real_time_factor {self._rtf:g}; joints {", ".join(self.joint_names)}')

    # --- set-up ---------------------------------------------------------------------------------
    def _create_world(self, object_id, hand, variant, density):
        from graspq_core.hands import load_hand
        from graspq_core.objects import BUILTINS, load_object
        from graspq_core.simulation.world import World
        key = self.policy.object(object_id)
        if key in BUILTINS:
            obj = load_object(key, variant=variant)
        elif variant != 'light':
            raise InputError(f'variant {variant!r}: meshes from data_dirs have one mass only')
        else:
            obj = load_object(key, density=density)
        return World.create(obj, load_hand(self.policy.hand(hand)))

    def _setup_robot(self, rate, truth_rate):
        w = self.world
        self._k = max(1, int(round(1.0 / (rate * w.dt))))
        self._truth_period = 1.0 / truth_rate
        self._settle_steps = max(int(round(float(w.cfg.protocol.settle_time) / w.dt)), 0)
        self._n_poses = len(w.obj.stable_poses())
        self._check_orientation(self._orientation)
        self.arm_names = []
        lower, upper = [], []
        for j in w.arm_ids:
            info = pb.getJointInfo(w.arm, j, physicsClientId=w.client)
            self.arm_names.append(info[1].decode())
            lower.append(info[8])
            upper.append(info[9])
        self._arm_index = {n: i for i, n in enumerate(self.arm_names)}
        self._arm_lower, self._arm_upper = np.array(lower), np.array(upper)
        mh = w.mhand
        self.hand_names = list(mh.names)
        self._hand_index = {n: i for i, n in enumerate(self.hand_names)}
        self.joint_names = self.arm_names + self.hand_names
        self._hand_ids = [int(j) for j in mh.joint_ids]
        self._lock = threading.Lock()
        # commanded state
        self._arm_q = np.asarray(w.cfg.arm.initial_joints, float).copy()
        if self._arm_q.shape != (7,) or (self._arm_q < self._arm_lower).any() \
                or (self._arm_q > self._arm_upper).any():
            raise InputError('arm.initial_joints must be 7 values inside the arm limits')
        self._arm_v = np.zeros(7)
        self._arm_motion = None       # Segments or None (holding)
        self._hold_target = None      # hand base target of the held arm (skips FK)
        self._hand_targets = mh.configuration()
        self._hand_forces = np.full(len(self.hand_names), mh.hold_torque)
        self._hand_motions = []       # _HandMotion
        self._measured_arm = self._arm_q.copy()   # the joints as the last tick measured them
        self._measured_hand = self._hand_targets.copy()
        self._hand_dirty = True
        self._placing = None          # {'end': step, 'event': Event, 'pose': matrix}
        self._next_truth = 0.0
        self._put_back(self._orientation)
        w.step(self._settle_steps)
        self._next_truth = w.sim_time

    def _serve_actions(self, actions):
        """The FollowJointTrajectory servers, on a node of their own spun by 4 threads: a
        running goal blocks a thread until it ends, and the driver's node has one thread."""
        import rclpy
        from rclpy.executors import MultiThreadedExecutor

        from graspq_nodes.trajectory_action import FollowJointTrajectoryServer
        for key, value in actions.items():
            _check_topic(f'{key}_action', value)
        node = rclpy.create_node(f'{self.get_name()}_controllers',
                                 namespace=self.get_namespace(), context=self.context)
        executor = MultiThreadedExecutor(num_threads=4, context=self.context)
        executor.add_node(node)
        servers = [FollowJointTrajectoryServer(node, name, _SimController(self, which))
                   for which, name in actions.items()]
        thread = threading.Thread(target=executor.spin, daemon=True, name='sim_driver_actions')
        thread.start()
        return {'node': node, 'executor': executor, 'thread': thread, 'servers': servers}

    def _check_fault(self, value):
        if value not in TRAJECTORY_FAULTS:
            raise InputError(f'trajectory_fault must be one of '
                             f'{", ".join(repr(f) for f in TRAJECTORY_FAULTS)}, not {value!r}')

    def _check_orientation(self, value):
        if not isinstance(value, int) or not 0 <= value < self._n_poses:
            raise InputError(f'orientation_id must be an integer in [0, {self._n_poses}) for '
                             f'{self.world.obj.id}, got {value!r}')

    def _on_parameters(self, params):
        for p in params:
            try:
                if p.name == 'orientation_id':
                    self._check_orientation(p.value)
                elif p.name == 'publish_joint_states' and not isinstance(p.value, bool):
                    raise InputError('publish_joint_states must be a bool')
                elif p.name == 'trajectory_fault':
                    self._check_fault(p.value)
            except InputError as exc:
                return SetParametersResult(successful=False, reason=str(exc))
        for p in params:
            if p.name == 'orientation_id':
                self._orientation = p.value
            elif p.name == 'publish_joint_states':
                self._publish_states = p.value
            elif p.name == 'trajectory_fault':
                self._trajectory_fault = p.value
                if p.value:
                    self.get_logger().warning(f'trajectory_fault: {p.value}')
        return SetParametersResult(successful=True)

    # --- time -----------------------------------------------------------------------------------
    def _stamp(self):
        return Time(nanoseconds=self._t0_ns + int(round(self.world.sim_time * 1e9))).to_msg()

    def _start_time(self, header):
        """Driver (sim) time a trajectory starts: now, or its stamp when that is later."""
        now = self.world.sim_time
        stamp_ns = int(header.stamp.sec) * 1_000_000_000 + int(header.stamp.nanosec)
        if stamp_ns == 0:
            return now
        return max(now, (stamp_ns - self._t0_ns) * 1e-9)

    # --- commands -------------------------------------------------------------------------------
    def _on_arm(self, msg):
        try:
            if not msg.points:
                self._hold('arm')
                self.get_logger().info('arm: empty trajectory, holding position')
                return
            parsed = self._parse('arm', msg)
        except InputError as exc:
            self.get_logger().error(f'rejected: {exc}')
            return
        self._start('arm', parsed, msg.header)

    def _on_hand(self, msg):
        try:
            if not msg.points:
                raise InputError('hand trajectory: no points')
            parsed = self._parse('hand', msg)
        except InputError as exc:
            self.get_logger().error(f'rejected: {exc}')
            return
        self._start('hand', parsed, msg.header)

    def _parse(self, which, msg):
        """A trajectory of the arm or hand checked (InputError names the first problem)."""
        if which == 'arm':
            return parse_trajectory(msg, self._arm_index, self._arm_lower, self._arm_upper,
                                    'arm trajectory', need_all=True)
        mh = self.world.mhand
        return parse_trajectory(msg, self._hand_index, mh.lower, mh.upper, 'hand trajectory',
                                need_all=False, efforts=True)

    def _start(self, which, parsed, header):
        """Follow a checked trajectory from now (or its stamp); returns (columns, Segments of
        the motion in driver time). A new trajectory replaces the joints' current one."""
        cols, times, points, limits = parsed
        with self._lock:
            start = self._start_time(header)
            if which == 'arm':
                q = np.empty_like(points)
                q[:, cols] = points
                if times[0] > 0:   # from where the arm is commanded now
                    times = np.concatenate([[0.0], times])
                    q = np.vstack([self._arm_q, q])
                motion = Segments(start + times, q)
                if self._trajectory_fault != 'stall':
                    self._arm_motion = motion
                    self._hold_target = None
                else:   # fault injection: the arm stays where it is, as a blocked arm would
                    self._arm_motion = None
                    self._arm_v[:] = 0.0
                return np.arange(len(self.arm_names)), motion
            hold = np.full(len(cols), self.world.mhand.hold_torque)
            efforts = np.array([hold if e is None else e for e in limits])
            self._release_hand_joints(cols)
            if len(times) == 1 and times[0] == 0.0:
                self._hand_targets[cols] = points[0]
                self._hand_forces[cols] = efforts[0]
                self._hand_dirty = True
                return cols, Segments([start], points[:1])
            if times[0] > 0:
                times = np.concatenate([[0.0], times])
                points = np.vstack([self._hand_targets[cols], points])
                efforts = np.vstack([efforts[:1], efforts])
            motion = Segments(start + times, points, efforts)
            self._hand_motions.append(_HandMotion(cols, motion))
            return cols, motion

    def _hold(self, which):
        """Stop the arm or the hand where it is now."""
        with self._lock:
            if which == 'arm':
                self._arm_motion = None
                self._arm_v[:] = 0.0
            else:
                self._hand_motions = []
                self._hand_targets[:] = np.clip(self._measured_hand, self.world.mhand.lower,
                                                self.world.mhand.upper)
                self._hand_dirty = True

    def _on_hand_forward(self, msg):
        mh = self.world.mhand
        q = np.array(msg.data, dtype=float)
        try:
            if q.shape != (len(self.hand_names),):
                raise InputError(f'hand command: {len(q)} values for {len(self.hand_names)} '
                                 f'joints ({", ".join(self.hand_names)})')
            if not np.isfinite(q).all():
                raise InputError('hand command: values not finite')
            outside = (q < mh.lower - LIMIT_TOL) | (q > mh.upper + LIMIT_TOL)
            if outside.any():
                j = int(np.argmax(outside))
                raise InputError(f'hand command: {self.hand_names[j]} = {q[j]:.6g} outside its '
                                 f'limits [{mh.lower[j]:.6g}, {mh.upper[j]:.6g}]')
        except InputError as exc:
            self.get_logger().error(f'rejected: {exc}')
            return
        with self._lock:
            self._hand_motions = []
            self._hand_targets[:] = q
            self._hand_forces[:] = mh.hold_torque
            self._hand_dirty = True

    def _release_hand_joints(self, cols):
        """A new hand command takes ``cols`` from the hand trajectories still running."""
        taken = set(int(c) for c in cols)
        for motion in self._hand_motions:
            motion.mask &= np.array([int(c) not in taken for c in motion.cols])
        self._hand_motions = [m for m in self._hand_motions if m.mask.any()]

    # --- the control loop -----------------------------------------------------------------------
    def _advance(self, t):
        """Set the arm joints and the hand motors for the physics step ending at ``t``."""
        w = self.world
        motion = self._arm_motion
        if motion is not None:
            self._arm_q, self._arm_v, _ = motion.sample(t)
            if t >= motion.end:
                self._arm_motion = None
                self._arm_v = np.zeros(7)
            w.set_arm(self._arm_q)
        elif self._hold_target is None:
            w.set_arm(self._arm_q)
            self._hold_target = w.target.copy()
        else:
            w.set_arm(self._arm_q, hand_target=self._hold_target)
        if self._hand_motions:
            for m in list(self._hand_motions):
                q, _, i = m.segments.sample(t)
                cols = m.cols[m.mask]
                self._hand_targets[cols] = q[m.mask]
                self._hand_forces[cols] = m.segments.efforts[i][m.mask]
                if t >= m.segments.end:
                    self._hand_motions.remove(m)
            self._hand_dirty = True
        if self._hand_dirty:
            w.mhand.command(self._hand_targets, self._hand_forces)
            self._hand_dirty = False

    def _control_loop(self):
        tick = self.guarded('control loop', self._tick)
        due = time.monotonic()
        while not self._loop_stop.is_set() and not self.stopping.is_set():
            tick()
            due += self._period
            now = time.monotonic()
            if now - due > LATE_TICK:
                # overloaded: say so, and go on from now (the simulation slows down; its
                # clock, which stamps everything, stays consistent)
                self.get_logger().warning(f'control loop {now - due:.2f} s late (the machine '
                                          'is overloaded)')
                due = now
            self._loop_stop.wait(max(due - now, 0.0))

    def _tick(self):
        with self._lock:
            w = self.world
            if w is None:   # closed
                return
            for _ in range(self._k):
                self._advance((w.steps + 1) * w.dt)
                w.step()
            stamp = self._stamp()
            hand = pb.getJointStates(w.hand_body, self._hand_ids, physicsClientId=w.client)
            self._measured_arm = np.asarray(w.arm_positions(), float)
            self._measured_hand = np.array([h[0] for h in hand], float)
            states = None
            if self._publish_states:
                states = JointState(name=self.joint_names)
                states.header.stamp = stamp
                states.position = [float(v) for v in self._measured_arm] + \
                    [float(v) for v in self._measured_hand]
                states.velocity = [float(v) for v in self._arm_v] + [float(h[1]) for h in hand]
                states.effort = [0.0] * 7 + [float(h[3]) for h in hand]
            frames = None
            if states is not None and self._tf_period is not None \
                    and w.sim_time + 1e-9 >= self._next_tf:
                frames = dict(zip(self.joint_names, states.position))
                self._next_tf = max(self._next_tf + self._tf_period, w.sim_time)
            truth = None
            if w.sim_time + 1e-9 >= self._next_truth:
                truth = pose_to_msg(_pose(w.object_pose()), stamp)
                self._next_truth += self._truth_period
                if self._next_truth < w.sim_time:
                    self._next_truth = w.sim_time + self._truth_period
            placing = self._placing
            if placing is not None and w.steps >= placing['end']:
                placing['pose'] = w.object_pose()
                self._placing = None
                placing['event'].set()
        self._clock_pub.publish(Clock(clock=stamp))
        if states is not None:
            self._js_pub.publish(states)
        if frames is not None:   # the joint state's stamp: tf and joint states agree
            self._tf.publish(frames, stamp)
        if truth is not None:
            self._truth_pub.publish(truth)

    # --- placing the object ---------------------------------------------------------------------
    def _put_back(self, orientation_id):
        """Restore the rest state of stable pose ``orientation_id`` with the robot where it is
        commanded (as SimRobot.start_try, which starts from the initial joints and open hand)."""
        w = self.world
        self._check_orientation(orientation_id)
        rest = w.resting_pose(orientation_id)
        w.restore_rest(orientation_id)
        w.set_arm(self._arm_q, teleport_hand=True)
        self._hold_target = None if self._arm_motion is not None else w.target.copy()
        w.mhand.reset(self._hand_targets)
        w.mhand.command(self._hand_targets, self._hand_forces)
        w.set_object_pose(rest)
        return rest

    def _place_object(self, request, response, work):
        orientation = self._orientation
        done = threading.Event()
        placing = {'event': done, 'pose': None}
        with self._lock:
            self._put_back(orientation)
            placing['end'] = self.world.steps + self._settle_steps
            if self._settle_steps == 0:
                placing['pose'] = self.world.object_pose()
                done.set()
            else:
                self._placing = placing
        while not done.wait(0.05):
            work.check()
        p = _pose(placing['pose'])
        response.success = True
        response.message = (
            f'{self.world.obj.id} placed in stable pose {orientation}: position '
            f'[{", ".join(f"{v:.4f}" for v in p.position)}] m, quaternion (x, y, z, w) '
            f'[{", ".join(f"{v:.4f}" for v in p.quaternion)}] in world')
        return response

    def stop_control_loop(self):
        """Stop ticking (the node keeps its world; tests tick it by hand)."""
        loop = getattr(self, '_loop', None)
        if loop is not None:
            self._loop_stop.set()
            loop.join(5.0)

    def close(self):
        servers = getattr(self, '_servers', None)
        if servers is not None:
            servers['executor'].shutdown(timeout_sec=1.0)
            for server in servers['servers']:
                server.destroy()
            servers['node'].destroy_node()
            self._servers = None
        self.stop_control_loop()
        world = getattr(self, 'world', None)
        if world is not None:
            with self._lock:
                world.close()
            self.world = None


class _SimController:
    """The driver's arm or hand as a FollowJointTrajectory server sees its controller."""

    def __init__(self, driver, which):
        self._driver, self._which = driver, which
        self.joint_names = list(driver.arm_names if which == 'arm' else driver.hand_names)
        self.need_all = which == 'arm'

    def check(self, trajectory):
        if not trajectory.points:
            raise InputError(f'{self._which} trajectory: no points')
        self._driver._parse(self._which, trajectory)

    def start(self, trajectory):
        parsed = self._driver._parse(self._which, trajectory)
        return self._driver._start(self._which, parsed, trajectory.header)

    def now(self):
        return self._driver.world.sim_time

    def positions(self):
        return (self._driver._measured_arm if self._which == 'arm'
                else self._driver._measured_hand).copy()

    def hold(self):
        self._driver._hold(self._which)

    def fault(self):
        return self._driver._trajectory_fault if self._which == 'arm' else ''


def _check_topic(key, value):
    from rclpy.exceptions import InvalidTopicNameException
    from rclpy.validate_topic_name import validate_topic_name
    try:
        validate_topic_name(value)
    except InvalidTopicNameException as exc:
        raise InputError(f'{key}: {value[:60]!r} is not a name ({exc})'.splitlines()[0]) from None


def _pose(matrix):
    from graspq_core.simulation.world import matrix_pose
    position, quaternion = matrix_pose(matrix)
    return Pose(np.array(position), np.array(quaternion), 'world')


def main(args=None):
    # one executor thread: commands at 120 Hz are dispatched on time (on the multi-threaded
    # executor they arrived up to a second late, and a closing hand lagged its targets); the
    # control loop and place_object's wait for it are not executor callbacks
    return run(SimDriver, args, threads=1)


if __name__ == '__main__':
    main()
