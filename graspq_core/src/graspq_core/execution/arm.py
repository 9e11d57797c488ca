"""Arm kinematics and motions: IK with reach check, positioning noise, joint- and line motions.

Inverse kinematics runs on a second, private pybullet DIRECT client holding a copy of the arm+hand
URDF, so that the iterative refinement (solve, set the joints, measure, solve again) never
teleports the arm of the simulated world. The end effector is the hand base frame itself.

Motions in the world are dynamic for the hand and the object: the hand's mount constraint moves
along the planned line step by step while the kinematic arm follows its joint waypoints
(:func:`follow`). Only the moves from the initial pose to the pre-grasp pose and back are
teleports (:meth:`World.set_arm` with ``teleport_hand``), since nothing is touched then.
"""

import numpy as np
import pybullet as pb
from scipy.spatial.transform import Rotation, Slerp

from graspq_core.simulation.mount import ARM_JOINTS, MOUNT_JOINT
from graspq_core.hands.model import pybullet_joint_index


def pose_error(a, b):
    """Position (m) and rotation angle (rad) between two (4, 4) transforms."""
    position = float(np.linalg.norm(a[:3, 3] - b[:3, 3]))
    cos = (np.trace(a[:3, :3].T @ b[:3, :3]) - 1.0) / 2.0
    angle = float(np.arccos(np.clip(cos, -1.0, 1.0)))
    return position, angle


def rotvec(rotation):
    """(3,) float rotation vector of a (3, 3) rotation matrix (cheaper than scipy for one)."""
    cos = np.clip((np.trace(rotation) - 1.0) / 2.0, -1.0, 1.0)
    angle = np.arccos(cos)
    axis = np.array([rotation[2, 1] - rotation[1, 2], rotation[0, 2] - rotation[2, 0],
                     rotation[1, 0] - rotation[0, 1]])
    norm = np.linalg.norm(axis)
    if norm < 1e-9:
        if angle < 1e-6:
            return 0.5 * axis
        # a half turn: the axis is the eigenvector of eigenvalue 1
        w, v = np.linalg.eigh(rotation + rotation.T)
        return angle * v[:, -1]
    return angle * axis / norm


def noisy_matrix(matrix, position_std, orientation_std, rng):
    """(4, 4) float: ``matrix`` followed by a random offset in its own frame (positioning noise)."""
    offset = np.eye(4)
    offset[:3, :3] = Rotation.from_rotvec(rng.normal(0.0, orientation_std, 3)).as_matrix()
    offset[:3, 3] = rng.normal(0.0, position_std, 3)
    return np.asarray(matrix) @ offset


class ArmKinematics:
    """IK and FK of the arm+hand body on a private client.

    Parameters
    ----------
    urdf_path : path of the combined URDF (:func:`graspq_core.simulation.mount.combined_urdf`)
    arm_cfg : the ``arm`` config section
    """

    def __init__(self, urdf_path, arm_cfg):
        self.cfg = arm_cfg
        self.client = pb.connect(pb.DIRECT)
        self.body = pb.loadURDF(str(urdf_path), useFixedBase=True, physicsClientId=self.client)
        index = pybullet_joint_index(self.body, self.client)
        self.arm_ids = [index[name] for name in ARM_JOINTS]
        self.ee = index[MOUNT_JOINT]
        movable = [j for j in range(pb.getNumJoints(self.body, physicsClientId=self.client))
                   if pb.getJointInfo(self.body, j, physicsClientId=self.client)[2]
                   != pb.JOINT_FIXED]
        # calculateInverseKinematics returns one value per movable joint, in index order
        self.columns = [movable.index(j) for j in self.arm_ids]
        info = [pb.getJointInfo(self.body, j, physicsClientId=self.client) for j in movable]
        self.lower = np.array([i[8] for i in info])
        self.upper = np.array([i[9] for i in info])
        self.rest = np.zeros(len(movable))
        self.rest[self.columns] = arm_cfg.initial_joints
        self.arm_lower = self.lower[self.columns]
        self.arm_upper = self.upper[self.columns]

    def _set(self, q):
        for j, value in zip(self.arm_ids, q):
            pb.resetJointState(self.body, j, float(value), physicsClientId=self.client)

    def fk(self, q):
        """(4, 4) float world <- hand base for arm joints ``q`` (7,)."""
        self._set(q)
        state = pb.getLinkState(self.body, self.ee, computeForwardKinematics=True,
                                physicsClientId=self.client)
        from graspq_core.simulation.world import pose_matrix
        return pose_matrix(state[4], state[5])

    def _jacobian(self, q):
        self._set(q)
        n = len(self.lower)
        full = np.zeros(n)
        full[self.columns] = q
        linear, angular = pb.calculateJacobian(self.body, self.ee, [0.0, 0.0, 0.0], list(full),
                                               [0.0] * n, [0.0] * n, physicsClientId=self.client)
        return np.vstack([np.asarray(linear)[:, self.columns],
                          np.asarray(angular)[:, self.columns]])

    def solve(self, target, seed=None, iterations=None):
        """Arm joints that put the hand base at ``target``.

        pybullet's null-space IK gives a first guess near the rest pose; damped least squares on
        the arm's Jacobian, clamped to the joint limits, refines it (pybullet's own solver stops
        millimetres short when a joint sits at its limit).

        Parameters
        ----------
        target : (4, 4) float, world <- hand base
        seed : (7,) float or None (the initial joints)
        iterations : int or None, refinement rounds (default ``ik_iterations``)

        Returns
        -------
        q : (7,) float, within the joint limits
        ok : bool, the reach check: FK(q) within the IK tolerances of ``target``
        error : (position m, angle rad) of FK(q) from ``target``
        """
        cfg = self.cfg
        rounds = int(cfg.ik_iterations if iterations is None else iterations)
        best, best_q = (np.inf, np.inf), None
        # a given seed (continuous motion along a line) is refined first: usually enough
        for start in (['seed', 'guess'] if seed is not None else ['guess']):
            q = self._guess(target, seed) if start == 'guess' else np.asarray(seed, dtype=float)
            q, error = self._refine(q, target, rounds)
            if error[0] + 0.1 * error[1] < best[0] + 0.1 * best[1]:
                best, best_q = error, q
            if best[0] <= 0.1 * cfg.ik_position_tolerance and \
                    best[1] <= 0.1 * cfg.ik_orientation_tolerance:
                break
        ok = best[0] <= cfg.ik_position_tolerance and best[1] <= cfg.ik_orientation_tolerance
        return best_q, bool(ok), best

    def _guess(self, target, seed):
        self._set(self.cfg.initial_joints if seed is None else seed)
        full = pb.calculateInverseKinematics(
            self.body, self.ee, list(target[:3, 3]),
            list(Rotation.from_matrix(target[:3, :3]).as_quat()), lowerLimits=list(self.lower),
            upperLimits=list(self.upper), jointRanges=list(self.upper - self.lower),
            restPoses=list(self.rest), maxNumIterations=50, residualThreshold=1e-5,
            physicsClientId=self.client)
        return np.clip(np.asarray(full)[self.columns], self.arm_lower, self.arm_upper)

    def _refine(self, q, target, rounds, damping=0.01):
        cfg = self.cfg
        previous = np.inf
        error = (np.inf, np.inf)
        for _ in range(max(rounds, 1)):
            current = self.fk(q)
            dp = target[:3, 3] - current[:3, 3]
            dw = rotvec(target[:3, :3] @ current[:3, :3].T)
            error = (float(np.linalg.norm(dp)), float(np.linalg.norm(dw)))
            cost = error[0] + 0.1 * error[1]
            if (error[0] <= 0.05 * cfg.ik_position_tolerance and
                    error[1] <= 0.05 * cfg.ik_orientation_tolerance) or cost > previous - 1e-7:
                return q, error  # converged, or stalled against a joint limit
            previous = cost
            jac = self._jacobian(q)
            e = np.concatenate([dp, dw])
            free = np.ones(len(q), dtype=bool)
            for _ in range(2):  # joints at a limit that push outwards are taken out, once
                j = jac[:, free]
                dq = np.zeros(len(q))
                dq[free] = j.T @ np.linalg.solve(j @ j.T + damping ** 2 * np.eye(6), e)
                blocked = ((q <= self.arm_lower + 1e-9) & (dq < 0)) | \
                          ((q >= self.arm_upper - 1e-9) & (dq > 0))
                if not (blocked & free).any():
                    break
                free &= ~blocked
            scale = min(1.0, 0.5 / max(np.abs(dq).max(), 1e-12))
            q = np.clip(q + scale * dq, self.arm_lower, self.arm_upper)
        return q, error

    def line(self, start, goal, seed, spacing):
        """Joint waypoints of a straight Cartesian line (slerped orientation).

        Parameters
        ----------
        start, goal : (4, 4) float, world <- hand base
        seed : (7,) float, joints at ``start``
        spacing : float, m between waypoints

        Returns
        -------
        waypoints : (k, 7) float, the first is ``seed``
        ok : bool, every waypoint passed the reach check
        """
        length = float(np.linalg.norm(goal[:3, 3] - start[:3, 3]))
        angle = pose_error(start, goal)[1]
        k = max(int(np.ceil(max(length / spacing, angle / 0.1))), 1)
        slerp = Slerp([0.0, 1.0], Rotation.from_matrix([start[:3, :3], goal[:3, :3]]))
        waypoints, ok, q = [np.asarray(seed, float)], True, np.asarray(seed, float)
        for s in np.linspace(0.0, 1.0, k + 1)[1:]:
            target = np.eye(4)
            target[:3, :3] = slerp([s]).as_matrix()[0]
            target[:3, 3] = (1 - s) * start[:3, 3] + s * goal[:3, 3]
            q, good, _ = self.solve(target, q, iterations=8)
            ok &= good
            waypoints.append(q)
        return np.array(waypoints), bool(ok)

    def close(self):
        if pb.isConnected(self.client):
            pb.disconnect(self.client)


def interpolate_poses(start, goal, n):
    """Poses from just after ``start`` to ``goal`` (lerp + slerp) in ``n`` equal steps.

    Returns
    -------
    poses : (n, 4, 4) float
    quaternions : (n, 4) float, (x, y, z, w) of their rotations
    """
    s = np.linspace(0.0, 1.0, n + 1)[1:]
    slerp = Slerp([0.0, 1.0], Rotation.from_matrix([start[:3, :3], goal[:3, :3]]))
    rotations = slerp(s)
    out = np.tile(np.eye(4), (n, 1, 1))
    out[:, :3, :3] = rotations.as_matrix()
    out[:, :3, 3] = (1 - s)[:, None] * start[:3, 3] + s[:, None] * goal[:3, 3]
    return out, rotations.as_quat()


def follow(world, start, goal, waypoints, duration, during=None):
    """Move the hand dynamically along the straight line ``start`` -> ``goal``.

    The mount constraint's target advances every step; the kinematic arm's joints follow the IK
    waypoints (linear interpolation in time) every ``arm.arm_update_steps`` steps.

    Parameters
    ----------
    world : World
    start, goal : (4, 4) float, world <- hand base
    waypoints : (k, 7) float, rad, arm joints along the line (:meth:`ArmKinematics.line`)
    duration : float, s
    during : callable(step) or None, called after every step (e.g. to watch the object)

    Returns
    -------
    int, steps taken
    """
    waypoints = np.atleast_2d(waypoints)
    steps = max(int(np.ceil(duration / world.dt)), 1)
    targets, quaternions = interpolate_poses(start, goal, steps)
    every = max(int(world.cfg.arm.arm_update_steps), 1)
    last = len(waypoints) - 1
    for i in range(steps):
        if i % every == 0 or i == steps - 1:
            t = (i + 1) / steps * last
            lo = min(int(t), max(last - 1, 0))
            frac = t - lo
            q = (1 - frac) * waypoints[lo] + frac * waypoints[min(lo + 1, last)]
            world.set_arm(q, hand_target=targets[i])
        else:
            world.hold_hand(targets[i], quaternions[i])
        world.step()
        if during is not None:
            during(i)
    return steps


def settle(world, seconds):
    """Keep everything where it is for ``seconds`` of simulated time; returns the steps taken."""
    steps = max(int(round(seconds / world.dt)), 0)
    world.step(steps)
    return steps
