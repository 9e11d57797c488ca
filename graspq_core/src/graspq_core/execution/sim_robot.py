"""The simulated robot: the :class:`~graspq_core.execution.robot.Robot` interface over graspq's own
pybullet world (:class:`~graspq_core.simulation.world.World`) and arm kinematics.

Moves from the initial pose to the pre-grasp pose and back are kinematic (teleports, nothing is
touched there); everything from the pre-grasp pose to the release is simulated with the object
free. Step 5 closes the mounted hand with the closing model of the static closure
(:func:`graspq_core.closure.close_world_hand`) and reads the grasp with the same reader
(:func:`graspq_core.closure.read_grasp`).
"""

import numpy as np

from graspq_core.closure import ClosureSettings, close_world_hand, read_grasp
from graspq_core.execution.arm import follow, settle
from graspq_core.execution.feasibility import feasible
from graspq_core.execution.robot import Robot
from graspq_core.simulation.world import matrix_pose
from graspq_core.tracking import TrackingNoise, noisy_pose
from graspq_core.types import Pose


class SimRobot(Robot):
    """The simulated arm, hand, table and object of one :class:`World`.

    Parameters
    ----------
    world : World
    kin : ArmKinematics of the same robot (its private IK client)
    """

    backend = 'sim'

    def __init__(self, world, kin):
        self.world = world
        self.kin = kin

    @property
    def cfg(self):
        return self.world.cfg

    @property
    def obj(self):
        return self.world.obj

    @property
    def hand(self):
        return self.world.hand

    @property
    def joint_names(self):
        return tuple(self.world.mhand.names)

    # -- time ------------------------------------------------------------------------------
    @property
    def clock(self):
        return self.world.sim_time

    def wait(self, seconds):
        settle(self.world, seconds)

    # -- the scene -------------------------------------------------------------------------
    def expected_object_pose(self, orientation_id):
        """(4, 4) float: the pose stable pose ``orientation_id`` comes to rest in."""
        return self.world.resting_pose(orientation_id)

    def start_try(self, orientation_id, q_open):
        world = self.world
        rest = world.resting_pose(orientation_id)
        world.restore_rest(orientation_id)  # the same start whatever ran before
        world.set_arm(np.asarray(self.cfg.arm.initial_joints, float), teleport_hand=True)
        world.mhand.reset(q_open)
        world.set_object_pose(rest)
        settle(world, self.cfg.protocol.settle_time)
        return world.object_pose()

    def object_pose(self):
        return self.world.object_pose()

    def estimate_object_pose(self, true_pose, rng):
        noise = TrackingNoise(float(self.cfg.tracking.position_std),
                              float(self.cfg.tracking.orientation_std))
        return noisy_pose(Pose.from_matrix(true_pose), noise, rng).matrix()

    # -- arm -------------------------------------------------------------------------------
    def check_feasible(self, grasp, preshape, lift=0.0):
        return feasible(self.world, self.kin, grasp, preshape, lift=lift)

    def move_joints(self, q):
        self.world.set_arm(q, teleport_hand=True)

    def move_line(self, start, goal, duration, watch=None, seed=None):
        """As :meth:`Robot.move_line`, but timed by ``duration`` (s) and starting the IK from
        ``seed`` (7,) (default: the arm's joints now)."""
        seed = self.world.arm_positions() if seed is None else seed
        waypoints, ok = self.kin.line(start, goal, seed, float(self.cfg.arm.waypoint_spacing))
        follow(self.world, start, goal, waypoints, duration, watch)
        return ok

    def hand_pose(self):
        return self.world.hand_pose()

    def hand_target(self):
        return self.world.target.copy()

    def arm_joints(self):
        return self.world.arm_positions()

    def push_object(self, force):
        self.world.disturbance = np.array(force, dtype=float).reshape(3)

    def touches(self, what, distance=0.0, hand_only=False):
        body = {'object': self.world.object_body, 'table': self.world.table}[what]
        return self.world.robot_touches(body, distance, hand_only)

    # -- hand ------------------------------------------------------------------------------
    def open_configuration(self, preshape):
        return self.world.mhand.configuration(preshape)

    def set_hand(self, q):
        self.world.mhand.reset(q)

    def hand_joints(self):
        """(n,) float, the hand joints now."""
        return self.world.mhand.positions()

    def close_hand(self, q_open, max_time):
        settings = ClosureSettings.from_config(self.cfg)
        settings.max_time = float(max_time)
        return close_world_hand(self.world, q_open, settings)

    def open_hand(self, q_open, seconds):
        mh = self.world.mhand
        mh.command(q_open, np.full(len(q_open), 4.0 * mh.hold_torque))
        settle(self.world, seconds)

    def grasp_state(self, world_from_object):
        return read_grasp(self.world, world_from_object, ClosureSettings.from_config(self.cfg))

    # -- the try's time series -------------------------------------------------------------
    def start_stream(self, rate, rng):
        """Sample the try's time series (true and tracked object poses, hand poses, joint
        states) every 1 / ``rate`` s of simulation into the returned dict (the fields of
        :class:`graspq_core.bags.TryStream`); ``rng`` draws the tracking noise."""
        world = self.world
        stream: dict[str, list] = {'tracked_poses': [], 'true_object_poses': [], 'hand_poses': [],
                                   'joint_states': []}
        noise = TrackingNoise(float(self.cfg.tracking.position_std),
                              float(self.cfg.tracking.orientation_std))
        names = self.joint_names

        def sample():
            t = world.sim_time
            true = _fast_pose(world.object_pose())
            stream['true_object_poses'].append((t, true))
            stream['tracked_poses'].append((t, noisy_pose(true, noise, rng)))
            stream['hand_poses'].append((t, _fast_pose(world.hand_pose())))
            stream['joint_states'].append((t, names, world.mhand.positions()))

        world.record_every = max(int(round(1.0 / (float(rate) * world.dt))), 1)
        world.recorder = sample
        return stream

    def stop_stream(self):
        self.world.recorder = None


def _fast_pose(matrix):
    position, quaternion = matrix_pose(matrix)
    return Pose(np.array(position), np.array(quaternion), 'world')
