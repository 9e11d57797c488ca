"""control_msgs/action/FollowJointTrajectory: the ros backend's client and sim_driver's server.

The action is how MoveIt and ros2_control's joint_trajectory_controller (JTC) drive an arm: a
goal is a trajectory plus tolerances, and the controller says what became of it, which the topic
interface cannot (a rejected trajectory there only times out). Both sides follow JTC's
behaviour:

* an invalid trajectory (unknown or missing joints, a point of the wrong length, positions
  outside the limits, times that do not increase) is **rejected**;
* a new goal **preempts** the running one (which ends, here as aborted, "preempted");
* a running goal whose joints leave ``path_tolerance`` of the trajectory is **aborted** with
  ``PATH_TOLERANCE_VIOLATED``; one not within ``goal_tolerance`` of its last point by the
  trajectory's end + ``goal_time_tolerance`` is aborted with ``GOAL_TOLERANCE_VIOLATED``;
  tolerances of 0 are the server's defaults (here: not checked), -1 none (JointTolerance.msg);
* a goal whose cancel is requested stops where it is and ends **canceled**.

:class:`TrajectoryActionClient` sends goals from the thread that spins its node (rclpy's action
client loses a goal response that arrives before ``send_goal_async`` has registered the goal
when another thread spins it, ros2/rclpy#1123) and keeps the state of each goal it sent; a goal
superseded by a newer one of the same client is no longer anyone's concern.
:func:`fault_of` turns a goal's end into the reason code that ends the try
(graspq_core.execution.protocol.reasons).
"""

import threading
import time

from action_msgs.msg import GoalStatus
from control_msgs.action import FollowJointTrajectory
from control_msgs.msg import JointTolerance
import numpy as np
from rclpy.duration import Duration

from graspq_core.errors import InputError

Result = FollowJointTrajectory.Result

#: s between two looks of a running goal at the controller's state
SERVER_PERIOD = 0.005
#: s between feedback messages of a running goal
FEEDBACK_PERIOD = 0.05


# --- client ------------------------------------------------------------------------------------
class SentGoal:
    """What became of one goal: ``status`` 'sending', 'rejected', 'accepted', 'succeeded',
    'aborted', 'canceled' or 'lost' (the server went away); ``error_code`` and
    ``error_string`` of its result; ``superseded`` once a newer goal of the client was sent."""

    def __init__(self, what):
        self.what = what
        self.status = 'sending'
        self.error_code, self.error_string = Result.SUCCESSFUL, ''
        self.superseded = False
        self.handle = None


def fault_of(goal):
    """(reason, message) when ``goal`` ended so that the try cannot go on, else None."""
    if goal is None or goal.superseded:
        return None
    said = f': {goal.error_string[:160]}' if goal.error_string else ''
    if goal.status == 'rejected':
        return 'trajectory_rejected', f'the controller rejected {goal.what}{said}'
    if goal.status == 'canceled':
        return 'trajectory_cancelled', f'{goal.what} was cancelled by someone else{said}'
    if goal.status == 'aborted':
        reason = {Result.GOAL_TOLERANCE_VIOLATED: 'goal_tolerance_violated',
                  Result.PATH_TOLERANCE_VIOLATED: 'path_tolerance_violated'}.get(
                      goal.error_code, 'trajectory_aborted')
        return reason, f'the controller aborted {goal.what} (error code {goal.error_code}){said}'
    if goal.status == 'lost':
        return 'robot_timeout', f'the action server went away during {goal.what}'
    return None


class TrajectoryActionClient:
    """A FollowJointTrajectory client on ``node``, which ``executor`` spins in another thread.

    on_change : callable(), called (in the executor's thread) whenever a goal's state changes
    """

    def __init__(self, node, executor, name, on_change):
        from rclpy.action import ActionClient
        self.name = name
        self._client = ActionClient(node, FollowJointTrajectory, name)
        self._executor = executor
        self._on_change = on_change
        self._current = None

    def ready(self):
        """True when the action server is on the graph."""
        return self._client.server_is_ready()

    def send(self, trajectory, what, goal_tolerance=None, goal_time_tolerance=0.0):
        """Send ``trajectory`` (trajectory_msgs/JointTrajectory); returns its SentGoal.

        goal_tolerance : dict joint name -> rad, or None (the server's defaults)
        goal_time_tolerance : s after the trajectory's end by which the joints must be there
        """
        goal = FollowJointTrajectory.Goal(trajectory=trajectory)
        for name, tolerance in (goal_tolerance or {}).items():
            goal.goal_tolerance.append(JointTolerance(name=name, position=float(tolerance)))
        goal.goal_time_tolerance = Duration(seconds=float(goal_time_tolerance)).to_msg()
        sent = SentGoal(what)
        previous, self._current = self._current, sent
        if previous is not None:
            previous.superseded = True
        self._executor.create_task(self._send, goal, sent)
        return sent

    def _send(self, goal, sent):
        future = self._client.send_goal_async(goal)
        future.add_done_callback(lambda f: self._on_response(f, sent))

    def _on_response(self, future, sent):
        handle = future.result()
        if handle is None or not handle.accepted:
            sent.status = 'rejected'
        else:
            sent.status, sent.handle = 'accepted', handle
            handle.get_result_async().add_done_callback(lambda f: self._on_result(f, sent))
        self._on_change()

    def _on_result(self, future, sent):
        answer = future.result()
        if answer is None:
            sent.status = 'lost'
        else:
            sent.status = {GoalStatus.STATUS_SUCCEEDED: 'succeeded',
                           GoalStatus.STATUS_CANCELED: 'canceled',
                           GoalStatus.STATUS_ABORTED: 'aborted'}.get(answer.status, 'aborted')
            sent.error_code = int(answer.result.error_code)
            sent.error_string = str(answer.result.error_string)
        self._on_change()

    def destroy(self):
        self._client.destroy()


# --- server ------------------------------------------------------------------------------------
class FollowJointTrajectoryServer:
    """JTC-like FollowJointTrajectory server of one controller of a simulated robot.

    Parameters
    ----------
    node : rclpy Node (spun by a multi-threaded executor: a running goal blocks one thread)
    name : str, the action's name (``/arm_controller/follow_joint_trajectory``)
    controller : object with
        ``joint_names`` (list of str), ``need_all`` (bool: every joint in every goal),
        ``check(trajectory)`` (raises InputError: the goal is rejected),
        ``start(trajectory)`` -> (columns (n,) int, segments with ``sample(t)`` and ``end``),
        ``now()`` (s, the robot's clock), ``positions()`` ((n_joints,) measured),
        ``hold()`` (stop where it is), ``fault()`` ('' or the injected fault: 'reject',
        'abort')
    """

    def __init__(self, node, name, controller):
        from rclpy.action import ActionServer, CancelResponse, GoalResponse
        from rclpy.callback_groups import ReentrantCallbackGroup
        self.controller = controller
        self._lock = threading.Lock()
        self._active = None
        self._goal_response = GoalResponse
        self._server = ActionServer(
            node, FollowJointTrajectory, name, self._execute, goal_callback=self._on_goal,
            handle_accepted_callback=self._on_accepted,
            cancel_callback=lambda handle: CancelResponse.ACCEPT,
            callback_group=ReentrantCallbackGroup())
        self._node = node
        self._logger = node.get_logger()
        self.name = name

    def _on_goal(self, goal):
        try:
            if self.controller.fault() == 'reject':
                raise InputError('rejecting every goal (sim_driver trajectory_fault: reject)')
            self.controller.check(goal.trajectory)
            known = set(self.controller.joint_names)
            for tolerance in list(goal.path_tolerance) + list(goal.goal_tolerance):
                if tolerance.name not in known:
                    raise InputError(f'tolerance for unknown joint {tolerance.name[:60]!r}')
        except InputError as exc:
            self._logger.error(f'{self.name}: goal rejected: {exc}')
            return self._goal_response.REJECT
        return self._goal_response.ACCEPT

    def _on_accepted(self, handle):
        with self._lock:   # a new goal preempts the running one, as JTC's do
            self._active = handle
        handle.execute()

    def _tolerances(self, entries, columns):
        """(n,) rad per joint of the goal: 0 = unchecked (server default), -1 = none."""
        names = [self.controller.joint_names[c] for c in columns]
        out = np.zeros(len(columns))
        for t in entries:
            if t.name in names and t.position != 0:
                out[names.index(t.name)] = t.position
        return out

    def _execute(self, handle):
        goal = handle.request
        result = Result()
        columns, segments = self.controller.start(goal.trajectory)
        path = self._tolerances(goal.path_tolerance, columns)
        final = self._tolerances(goal.goal_tolerance, columns)
        grace = goal.goal_time_tolerance.sec + 1e-9 * goal.goal_time_tolerance.nanosec
        names = [self.controller.joint_names[c] for c in columns]
        start = self.controller.now()
        last_feedback = 0.0
        while True:
            with self._lock:
                preempted = self._active is not handle
            if preempted:
                result.error_code = Result.INVALID_GOAL
                result.error_string = 'preempted by a newer goal'
                handle.abort()
                return result
            if handle.is_cancel_requested:
                self.controller.hold()
                handle.canceled()
                result.error_string = 'cancelled'
                return result
            t = self.controller.now()
            desired, _, _ = segments.sample(t)
            actual = self.controller.positions()[columns]
            error = actual - desired
            if time.monotonic() - last_feedback > FEEDBACK_PERIOD:
                last_feedback = time.monotonic()
                handle.publish_feedback(_feedback(names, desired, actual, error,
                                                  self._node.get_clock().now().to_msg()))
            if self.controller.fault() == 'abort' and t >= start + 0.5 * (segments.end - start):
                self.controller.hold()
                result.error_code = Result.INVALID_GOAL
                result.error_string = 'the controller stopped (sim_driver trajectory_fault: abort)'
                handle.abort()
                return result
            checked = path > 0
            if t < segments.end and (np.abs(error) > path)[checked].any():
                j = int(np.argmax(np.where(checked, np.abs(error) - path, -np.inf)))
                self.controller.hold()
                result.error_code = Result.PATH_TOLERANCE_VIOLATED
                result.error_string = (f'{names[j]} is {abs(error[j]):.4f} from the trajectory '
                                       f'(path tolerance {path[j]:g})')
                handle.abort()
                return result
            if t >= segments.end:
                away = np.abs(actual - segments.points[-1])
                checked = final > 0
                if not (away > final)[checked].any():
                    handle.succeed()
                    return result
                if grace > 0 and t > segments.end + grace:
                    j = int(np.argmax(np.where(checked, away - final, -np.inf)))
                    result.error_code = Result.GOAL_TOLERANCE_VIOLATED
                    result.error_string = (f'{names[j]} is {away[j]:.4f} from its goal '
                                           f'{grace:g} s after the trajectory ended (goal '
                                           f'tolerance {final[j]:g})')
                    handle.abort()
                    return result
            time.sleep(SERVER_PERIOD)

    def destroy(self):
        self._server.destroy()


def _feedback(names, desired, actual, error, stamp):
    from trajectory_msgs.msg import JointTrajectoryPoint
    feedback = FollowJointTrajectory.Feedback(joint_names=list(names))
    feedback.header.stamp = stamp
    feedback.desired = JointTrajectoryPoint(positions=[float(v) for v in desired])
    feedback.actual = JointTrajectoryPoint(positions=[float(v) for v in actual])
    feedback.error = JointTrajectoryPoint(positions=[float(v) for v in error])
    return feedback
