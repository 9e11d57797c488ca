"""The simulated execution world: floor, table, KUKA iiwa with the hand on its flange, free object.

World frame: the arm base at the origin, z up, the table in front of the arm along +x
(``config.yaml`` ``table``). The object is a free dynamic body (mass and inertia of its variant,
collision shape = its convex parts) resting on the table in one of its stable poses
(:meth:`graspq_core.objects.ObjectModel.stable_poses`); the gravity vector in the object frame
(thesis Fig. 5.9) follows from that pose.

Arm and hand (``docs/execution.md``):

* The arm (pybullet_data ``kuka_iiwa/model.urdf``, base fixed at the origin) is *kinematic*: its
  joints follow the planned joint trajectory exactly (:meth:`World.set_arm`), as a stiff
  industrial position controller does; its positioning error is modelled as noise on the targets
  (:func:`graspq_core.execution.arm.noisy_matrix`). It collides with the table and the object.
* The hand is a free multibody held at the flange pose ``lbr_iiwa_link_7 x mount`` by a
  ``JOINT_FIXED`` constraint (max force ``mount.max_force``), its fingers driven by its closing
  rule. Only the hand and the object are dynamic, which keeps a step around ten times cheaper than
  simulating the 7-joint arm under the hand (the solver cost grows with the chain behind every
  contact).

Gravity acts on the object only (``physics.compensate_robot_gravity``, default true): pybullet's
global gravity is off and the object's weight is applied at its centre of mass before every step,
as on a gravity-compensated robot. Every step must therefore go through :meth:`World.step` (or
:class:`MountedHand`'s ``command``, which :func:`graspq_core.closure.close_hand` calls before each
of its steps).

pybullet multiplies the lateral friction of the two bodies in contact. To make the configured
values the *pair* coefficients, the object gets friction 1, the hand links ``hand_object`` and the
table ``table_object``.

pybullet reports a body's pose at its centre of mass; :meth:`World.object_pose` and
:meth:`World.hand_pose` convert to the URDF / mesh frames.
"""

import os
from typing import TYPE_CHECKING, Any

import numpy as np
import pybullet as pb
import pybullet_data

from graspq_core.errors import InputError
from graspq_core.simulation.config import Section, load_config
from graspq_core.simulation.mount import (ARM_JOINTS, FLANGE_LINK, arm_urdf_path, combined_urdf,
                                         mount_matrix)
from graspq_core.hands import load_hand
from graspq_core.hands.bullet import SELF_COLLISION, HandBody, exclude_pairs
from graspq_core.hands.model import HandModel, pybullet_joint_index

if TYPE_CHECKING:
    from graspq_core.objects.model import ObjectModel

TABLE_THICKNESS = 0.04
#: m above the table top where a world without an arm keeps its hand between uses
HAND_PARK = 1.0
#: World positions (m) of the hand, the object and the arm's base while a saved state is
#: restored: far from the scene and from each other (:meth:`World._restore`).
_APART = ((0.0, 0.0, 50.0), (0.0, 50.0, 50.0), (50.0, 0.0, 50.0))


def pose_matrix(position, quaternion):
    """(4, 4) float from a position (3,) and a quaternion (x, y, z, w)."""
    matrix = np.eye(4)
    matrix[:3, :3] = np.reshape(pb.getMatrixFromQuaternion(list(quaternion)), (3, 3))
    matrix[:3, 3] = position
    return matrix


def matrix_pose(matrix):
    """(position (3,), quaternion (4,) x, y, z, w) of a (4, 4) transform, for pybullet calls.

    Shepperd's method; scipy's Rotation costs ~100 us a call, too much once per step.
    """
    m = np.asarray(matrix, dtype=float)
    r = m[:3, :3]
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    if trace > 0:
        s = 2.0 * np.sqrt(trace + 1.0)
        q = [(r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, 0.25 * s]
    else:
        i = int(np.argmax([r[0, 0], r[1, 1], r[2, 2]]))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(max(1.0 + r[i, i] - r[j, j] - r[k, k], 1e-12))
        q = [0.0, 0.0, 0.0, (r[k, j] - r[j, k]) / s]
        q[i] = 0.25 * s
        q[j] = (r[j, i] + r[i, j]) / s
        q[k] = (r[k, i] + r[i, k]) / s
    quat = np.asarray(q)
    return list(m[:3, 3]), list(quat / np.linalg.norm(quat))


def gravity_in_object(world_from_object):
    """(3,) float, unit: the direction of gravity in the object frame (thesis Fig. 5.9).

    Parameters
    ----------
    world_from_object : (4, 4) float, the object's pose in the (z-up) world frame
    """
    return np.asarray(world_from_object)[:3, :3].T @ np.array([0.0, 0.0, -1.0])


def _inertial_offset(body, client, link=-1):
    """(4, 4) float: link (URDF) frame <- inertial (centre of mass) frame of a body's link."""
    info = pb.getDynamicsInfo(body, link, physicsClientId=client)
    return pose_matrix(info[3], info[4])


class MountedHand(HandBody):
    """The hand body of the arm + hand model, driven like a :class:`HandBody` (which
    :func:`graspq_core.closure.close_hand` uses); ``pre_step`` runs before every :meth:`step`."""

    def __init__(self, hand, body, client):
        self._attach(hand, body, client)
        self.pre_step = None

    def configuration(self, preshape=None):
        """(n_joints,) float: the preshape (mimic joints follow leaders), clipped to the limits."""
        config = dict(self.hand.preshapes[0])
        preshape = dict(preshape or {})
        for follower, (leader, mult) in self.hand.mimic.items():
            if leader in preshape and follower not in preshape:
                preshape[follower] = mult * float(preshape[leader])
        config.update(preshape)
        return np.clip([float(config.get(n, 0.0)) for n in self.names], self.lower, self.upper)

    def reset(self, q):
        """Teleport the hand joints to ``q`` at rest and hold them there."""
        for j, value in zip(self.joint_ids, q):
            pb.resetJointState(self.body, int(j), float(value), 0.0, physicsClientId=self.client)
        self.command(q, np.full(len(q), self.hold_torque))
        return np.asarray(q, dtype=float)

    def step(self):
        """One simulation step, after the world's pre-step hook (the object's weight: an
        external force lasts one step, so it is applied here and nowhere else; applied on a
        command it piled up over commands that no step followed, and the next closure started
        with a history-dependent push)."""
        if self.pre_step is not None:
            self.pre_step()
        pb.stepSimulation(physicsClientId=self.client)


class World:
    """One pybullet DIRECT client holding the execution scene for one object and hand.

    Build with :meth:`World.create`.

    Attributes
    ----------
    cfg : config Section; obj : ObjectModel; hand : HandModel
    client : int; arm, hand_body, object_body, table, plane : int, pybullet body ids
    arm_ids : list of int, pybullet joint indices of the 7 arm joints
    mhand : MountedHand
    mount : (4, 4) float, flange (link 7) <- hand base
    urdf_path : the arm+hand URDF for the kinematics (:class:`~.arm.ArmKinematics`)
    steps : int, simulation steps taken since the world was made
    """

    # set by create(), which builds a world without __init__
    with_arm: bool
    cfg: Section
    obj: 'ObjectModel'
    hand: HandModel
    client: int
    owns_client: bool
    steps: int
    recorder: Any
    record_every: int
    #: callable() or None, called before every physics step in the stepping thread (the
    #: executor node reads the joints for /tf there: pybullet clients are not thread-safe)
    step_listener: Any
    _resting: dict

    @classmethod
    def create(cls, obj, hand, config=None, client=None, arm=True):
        """Connect (or use ``client``), load the scene and return the world.

        Parameters
        ----------
        obj : objects.ObjectModel
        hand : HandModel or hand name
        config : config Section, or dict of overrides, or None for the defaults
        client : int or None
        arm : bool, load the arm; without it (the static closure's world) the hand is placed by
            :meth:`place_hand` and parked above the table (:data:`HAND_PARK`) between uses
        """
        self = cls()
        self.with_arm = bool(arm)
        self.cfg = config if hasattr(config, 'physics') else load_config(overrides=config)
        self.obj = obj
        self.hand = load_hand(hand)
        self.client = pb.connect(pb.DIRECT) if client is None else client
        self.owns_client = client is None
        self.steps = 0
        self.recorder = None
        self.record_every = 24
        self.step_listener = None
        self._load()
        return self

    @property
    def dt(self):
        return float(self.cfg.physics.timestep)

    @property
    def sim_time(self):
        return self.steps * self.dt

    def _load(self):
        c, cfg = self.client, self.cfg
        pb.resetSimulation(physicsClientId=c)
        self.compensated = bool(cfg.physics.get('compensate_robot_gravity', True))
        gravity = 0.0 if self.compensated else -float(cfg.physics.gravity)
        pb.setGravity(0, 0, gravity, physicsClientId=c)
        pb.setPhysicsEngineParameter(fixedTimeStep=self.dt,
                                     numSolverIterations=int(cfg.physics.solver_iterations),
                                     solverResidualThreshold=float(
                                         cfg.physics.get('solver_residual_threshold', 1e-7)),
                                     # sorted overlapping pairs: the solver visits contacts in
                                     # the same order whatever this client simulated before, so
                                     # a restored state replays exactly
                                     deterministicOverlappingPairs=1,
                                     physicsClientId=c)
        self.plane = pb.loadURDF(os.path.join(pybullet_data.getDataPath(), 'plane.urdf'),
                                 physicsClientId=c)
        self._load_table()
        self.mount = mount_matrix(cfg.mount.flange, cfg.mount.adapter, cfg.mount.yaw)
        self.urdf_path = combined_urdf(self.hand, cfg.mount.flange, cfg.mount.adapter,
                                       cfg.mount.yaw)
        self.arm, self.arm_ids, self.flange = None, [], None
        if self.with_arm:
            self._load_arm()
        self.hand_body = pb.loadURDF(str(self.hand.urdf_path), useFixedBase=False,
                                     flags=pb.URDF_USE_INERTIA_FROM_FILE | SELF_COLLISION,
                                     physicsClientId=c)
        self.mhand = MountedHand(self.hand, self.hand_body, c)
        exclude_pairs(self.mhand)
        self.hand_com = _inertial_offset(self.hand_body, c)
        mu = float(cfg.friction.hand_object)
        arm_links: range | tuple[int, ...] = (
            range(-1, pb.getNumJoints(self.arm, physicsClientId=c)) if self.arm is not None else ())
        for link in self.mhand.link_names:
            # bullet multiplies spinning coefficients too: 1 here makes the object's value the
            # pair value (left at pybullet's 0, any object value would be void). Not rolling:
            # a rolling coefficient on the bodies made restored tries non-reproducible
            pb.changeDynamics(self.hand_body, link, lateralFriction=mu, restitution=0.0,
                              spinningFriction=1.0,
                              linearDamping=0.0, angularDamping=0.0, physicsClientId=c)
            for arm_link in arm_links:  # arm and hand are one rigid robot at the flange
                pb.setCollisionFilterPair(self.arm, self.hand_body, arm_link, link, 0,
                                          physicsClientId=c)
        for arm_link in arm_links:  # the arm stands on the floor
            pb.setCollisionFilterPair(self.arm, self.plane, arm_link, -1, 0, physicsClientId=c)
        parent = np.linalg.inv(self.hand_com)  # the hand's URDF frame in its inertial frame
        position, quaternion = matrix_pose(parent)
        self.mount_constraint = pb.createConstraint(
            self.hand_body, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], position, [0, 0, 0],
            parentFrameOrientation=quaternion, physicsClientId=c)
        self._load_object()
        self._weight = np.array([0.0, 0.0, -float(cfg.physics.gravity) * float(self.obj.mass)])
        if not self.compensated:
            self._weight[:] = 0.0   # global gravity pulls the object already
        #: (3,) float, N: an external force on the object's centre of mass besides its weight
        #: (the protocol's optional disturbance), applied at every step until set back to zero
        self.disturbance = np.zeros(3)
        self.mhand.pre_step = self._object_forces
        self.park_robot()
        self._park_target = self.target.copy()
        self._open = self.mhand.configuration()
        self._command_canonically()
        # every resting pose settles from this state, whatever ran in the world before
        self._initial = pb.saveState(physicsClientId=c)

    def _command_canonically(self):
        # pybullet's saveState holds bodies, velocities and contacts, not commands: the motors'
        # targets and forces, the mount's target and the disturbance of whatever ran last stayed
        # in force after a restore. Fingers still closing on a parked hand changed how the
        # object settled into a new resting pose (the solver's residual test spans every
        # constraint), and every closing in that pose after it. Each restore sets them here.
        self.disturbance[:] = 0.0
        self.mhand.command(self._open, np.full(len(self._open), self.mhand.hold_torque))
        self.hold_hand(self._park_target)

    def _restore(self, state):
        """Restore a saved state and the commands it was saved under: the world then goes on
        exactly as a new world does from that state, whatever ran in it in between."""
        c = self.client
        bodies = (self.hand_body, self.object_body) + (() if self.arm is None else (self.arm,))
        for body, position in zip(bodies, _APART):
            pb.resetBasePositionAndOrientation(body, position, (0.0, 0.0, 0.0, 1.0),
                                               physicsClientId=c)
        # the broadphase drops the pairs the last run made (fingers on the object, the object on
        # the table) and their contact manifolds, so restoreState builds every manifold anew in
        # the sorted pair order, as in a new world. A manifold that outlived the restore kept
        # its place in the solver's order, and closings after it differed from a new world's
        pb.performCollisionDetection(physicsClientId=c)
        pb.restoreState(state, physicsClientId=c)
        self._command_canonically()

    def _load_arm(self):
        c = self.client
        self.arm = pb.loadURDF(str(arm_urdf_path()), useFixedBase=True, physicsClientId=c)
        arm_index = pybullet_joint_index(self.arm, c)
        self.arm_ids = [arm_index[name] for name in ARM_JOINTS]
        self.flange = arm_index['link:' + FLANGE_LINK]
        for j in range(pb.getNumJoints(self.arm, physicsClientId=c)):
            # kinematic arm: no motors may fight the joint resets
            pb.setJointMotorControl2(self.arm, j, pb.VELOCITY_CONTROL, force=0.0,
                                     physicsClientId=c)

    def park_robot(self):
        """The robot out of the way: the arm in its initial pose, or (no arm) the hand at
        :data:`HAND_PARK` above the table."""
        if self.with_arm:
            self.set_arm(self.cfg.arm.initial_joints, teleport_hand=True)
        else:
            park = np.eye(4)
            park[:3, 3] = list(self.cfg.object.xy) + [self.table_top + HAND_PARK]
            self.place_hand(park)

    def place_hand(self, target):
        """Teleport the hand base to ``target`` ((4, 4), world <- hand base) at rest and hold it
        there (kinematic placement: nothing may be in the way)."""
        self.hold_hand(target)
        position, quaternion = matrix_pose(np.asarray(target) @ self.hand_com)
        pb.resetBasePositionAndOrientation(self.hand_body, position, quaternion,
                                           physicsClientId=self.client)
        pb.resetBaseVelocity(self.hand_body, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)

    def _load_table(self):
        c, cfg = self.client, self.cfg
        size = np.asarray(cfg.table.size, float)
        half = [size[0] / 2, size[1] / 2, TABLE_THICKNESS / 2]
        shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=c)
        visual = pb.createVisualShape(pb.GEOM_BOX, halfExtents=half,
                                      rgbaColor=[0.55, 0.4, 0.25, 1], physicsClientId=c)
        self.table_top = float(cfg.table.height)
        center = list(cfg.table.center_xy) + [self.table_top - TABLE_THICKNESS / 2]
        self.table = pb.createMultiBody(0.0, shape, visual, center, physicsClientId=c)
        pb.changeDynamics(self.table, -1, lateralFriction=float(cfg.friction.table_object),
                          spinningFriction=1.0, physicsClientId=c)

    def _load_object(self):
        c, obj, cfg = self.client, self.obj, self.cfg
        path = getattr(obj, 'convex_parts_path', None)
        if not path or not os.path.isfile(str(path)):
            path = obj.collision_path  # pybullet uses the convex hull of a free body's mesh
        #: str, the OBJ file of the object's collision shape (convex parts) as loaded
        self.object_shape_path = str(path)
        shape = pb.createCollisionShape(pb.GEOM_MESH, fileName=str(path), physicsClientId=c)
        if shape < 0:
            raise InputError(f'pybullet cannot load the object mesh {path}')
        # the bounded static mesh: a scan's full mesh would cost seconds to load for a picture
        shown = getattr(obj, 'static_collision_path', None) or obj.collision_path
        visual = pb.createVisualShape(pb.GEOM_MESH, fileName=str(shown),
                                      rgbaColor=[0.85, 0.7, 0.35, 1.0], physicsClientId=c)
        moments, axes = obj.principal_inertia
        self.com_offset = pose_matrix(obj.center_of_mass, axes)
        self.object_body = pb.createMultiBody(
            baseMass=float(obj.mass), baseCollisionShapeIndex=shape, baseVisualShapeIndex=visual,
            basePosition=[0, 0, -5], baseInertialFramePosition=list(obj.center_of_mass),
            baseInertialFrameOrientation=list(axes), physicsClientId=c)
        pb.changeDynamics(self.object_body, -1, lateralFriction=1.0,
                          spinningFriction=float(cfg.friction.spinning),
                          rollingFriction=float(cfg.friction.rolling), restitution=0.0,
                          localInertiaDiagonal=list(np.maximum(moments, 1e-7)),
                          linearDamping=0.0, angularDamping=0.0, physicsClientId=c)

    # -- object ----------------------------------------------------------------------------------

    def stable_pose(self, orientation_id):
        """(4, 4) float world <- object: stable pose ``orientation_id`` resting on the table.

        The pose's centre of mass sits above ``object.xy``, turned by ``object.yaw`` about z.
        """
        poses = self.obj.stable_poses()
        if not 0 <= int(orientation_id) < len(poses):
            raise InputError(f'object {self.obj.id} has {len(poses)} stable poses; '
                             f'orientation {orientation_id} does not exist')
        resting = poses[int(orientation_id)][0]
        yaw = float(self.cfg.object.yaw)
        turn = np.eye(4)
        turn[:2, :2] = [[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]
        turn[:3, 3] = list(self.cfg.object.xy) + [self.table_top + 1e-4]
        return turn @ resting

    def resting_pose(self, orientation_id):
        """(4, 4) float world <- object: stable pose ``orientation_id`` after settling in the
        simulation (cached per world).

        The stable poses come from the mesh; the simulated body (its convex parts) may rest a
        little differently, e.g. a faceted bottle lying on its side rolls onto another facet.
        The object is dropped in the stable pose with the robot in its initial pose and simulated
        until it rests (``protocol.rest_time`` at most), so that every try starts from a pose
        the simulation keeps. The whole simulation state is saved then
        (:meth:`restore_rest`), so that tries do not depend on what ran before them.
        """
        cache = self.__dict__.setdefault('_resting', {})
        key = int(orientation_id)
        if key not in cache:
            start = self.stable_pose(key)
            self._restore(self._initial)
            self.set_object_pose(start)
            limit = int(float(self.cfg.protocol.rest_time) / self.dt)
            check = max(int(0.05 / self.dt), 1)
            for _ in range(0, limit, check):
                self.step(check)
                linear, angular = pb.getBaseVelocity(self.object_body, physicsClientId=self.client)
                if np.linalg.norm(linear) < 1e-3 and np.linalg.norm(angular) < 1e-2:
                    break
            cache[key] = (self.object_pose(), pb.saveState(physicsClientId=self.client))
        return cache[key][0].copy()

    def restore_rest(self, orientation_id):
        """Reset the whole simulation (bodies, velocities, contact caches) to the state saved
        when stable pose ``orientation_id`` came to rest: the start of every try."""
        self.resting_pose(orientation_id)
        self._restore(self._resting[int(orientation_id)][1])

    def set_object_pose(self, world_from_object):
        """Teleport the object (its mesh frame to ``world_from_object``, (4, 4)) at rest."""
        position, quaternion = matrix_pose(np.asarray(world_from_object) @ self.com_offset)
        pb.resetBasePositionAndOrientation(self.object_body, position, quaternion,
                                           physicsClientId=self.client)
        pb.resetBaseVelocity(self.object_body, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)

    def object_pose(self):
        """(4, 4) float world <- object (mesh frame), the true pose."""
        position, quaternion = pb.getBasePositionAndOrientation(self.object_body,
                                                                physicsClientId=self.client)
        return pose_matrix(position, quaternion) @ np.linalg.inv(self.com_offset)

    def _object_forces(self):
        # runs before every physics step, World.step's and the closing's (MountedHand.pre_step)
        if self.step_listener is not None:
            self.step_listener()
        force = self._weight + self.disturbance
        if not force.any():
            return
        com = pb.getBasePositionAndOrientation(self.object_body, physicsClientId=self.client)[0]
        pb.applyExternalForce(self.object_body, -1, force.tolist(), com, pb.WORLD_FRAME,
                              physicsClientId=self.client)

    # -- robot -----------------------------------------------------------------------------------

    def hand_pose(self):
        """(4, 4) float world <- hand base frame (the hand's URDF root frame), as simulated."""
        position, quaternion = pb.getBasePositionAndOrientation(self.hand_body,
                                                                physicsClientId=self.client)
        return pose_matrix(position, quaternion) @ np.linalg.inv(self.hand_com)

    def flange_target(self):
        """(4, 4) float world <- hand base where the arm's flange holds it (the mount target)."""
        state = pb.getLinkState(self.arm, self.flange, computeForwardKinematics=True,
                                physicsClientId=self.client)
        return pose_matrix(state[4], state[5]) @ self.mount

    def arm_positions(self):
        """(7,) float, rad, the arm joints."""
        states = pb.getJointStates(self.arm, self.arm_ids, physicsClientId=self.client)
        return np.array([s[0] for s in states])

    def set_arm(self, q, teleport_hand=False, hand_target=None):
        """Put the arm joints at ``q`` (7,) and hold the hand at the flange.

        Parameters
        ----------
        q : (7,) float, rad
        teleport_hand : bool, also move the hand body there at rest (kinematic moves only: no
            contact may be in the way); otherwise the mount constraint pulls it along
        hand_target : (4, 4) float or None, the hand base target when already known (skips FK)
        """
        pb.resetJointStatesMultiDof(self.arm, self.arm_ids, [[float(v)] for v in q],
                                    targetVelocities=[[0.0]] * len(self.arm_ids),
                                    physicsClientId=self.client)
        target = self.flange_target() if hand_target is None else hand_target
        if teleport_hand:
            self.place_hand(target)
        else:
            self.hold_hand(target)

    def hold_hand(self, target, quaternion=None):
        """Move the mount constraint's target to ``target`` (4, 4), world <- hand base.

        ``quaternion`` (x, y, z, w) of ``target``'s rotation may be given to save converting it.
        """
        self.target = np.array(target, dtype=float)
        if quaternion is None:
            position, quaternion = matrix_pose(target)
        else:
            position, quaternion = list(self.target[:3, 3]), list(quaternion)
        pb.changeConstraint(self.mount_constraint, position, quaternion,
                            maxForce=float(self.cfg.mount.max_force), physicsClientId=self.client)

    def step(self, n=1):
        """Advance the simulation by ``n`` steps (the object's weight, when gravity is compensated,
        and its :attr:`disturbance` applied before each)."""
        for _ in range(int(n)):
            self._object_forces()
            pb.stepSimulation(physicsClientId=self.client)
            self.steps += 1
            if self.recorder is not None and self.steps % self.record_every == 0:
                self.recorder()

    # -- contacts --------------------------------------------------------------------------------

    def robot_touches(self, other, distance=0.0, hand_only=False):
        """True when the hand (or, unless ``hand_only``, the arm) is within ``distance`` (m;
        negative = penetrating) of body ``other``; uses closest points, so no step is needed."""
        bodies = (self.hand_body,) if hand_only or self.arm is None else (self.hand_body, self.arm)
        for body in bodies:
            points = pb.getClosestPoints(body, other, distance=max(distance, 0.0),
                                         physicsClientId=self.client)
            if any(p[8] <= distance for p in points):
                return True
        return False

    def close(self):
        """Disconnect the client if this world made it."""
        if self.owns_client and pb.isConnected(self.client):
            pb.disconnect(self.client)


def nearest_stable_pose(obj, world_from_object):
    """The stable pose whose gravity direction (object frame) is nearest the object's in a pose.

    Parameters
    ----------
    obj : ObjectModel
    world_from_object : (4, 4) float, the object's pose in a z-up frame

    Returns
    -------
    index : int, into ``obj.stable_poses()`` (most probable first)
    angle : float, rad, between the two gravity directions
    """
    gravity = gravity_in_object(world_from_object)
    best, best_angle = 0, np.inf
    for i, (matrix, _) in enumerate(obj.stable_poses()):
        cos = float(np.clip(gravity_in_object(matrix) @ gravity, -1.0, 1.0))
        angle = float(np.arccos(cos))
        if angle < best_angle:
            best, best_angle = i, angle
    return best, best_angle
