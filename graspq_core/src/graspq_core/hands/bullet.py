"""A hand loaded into a pybullet client: reset to a configuration, drive its motors, read its state.

Loading the URDF is the slow part, so one :class:`HandBody` is made per hand and client and then
reset for every candidate.
"""

import numpy as np
import pybullet as pb

from graspq_core.hands.model import pybullet_joint_index
from graspq_core.hands.rules import build_motors


#: Fingers collide with each other (pybullet's default is no self-collision: fingers that closed
#: past each other interpenetrated, and the SDH wrapped small objects it cannot wrap); a link never
#: collides with the links it hangs from (palm and its own finger's links), as in a real hand's
#: joints.
SELF_COLLISION = pb.URDF_USE_SELF_COLLISION | pb.URDF_USE_SELF_COLLISION_EXCLUDE_ALL_PARENTS


class HandBody:
    """A hand model as a fixed-base pybullet multibody.

    Parameters
    ----------
    hand : HandModel
    client : int, pybullet physics client id
    implicit_cylinder : bool, URDF cylinders as exact cylinders (True) or as the convex meshes
        the simulated world's hand has (False: the same shapes, to the millimetre, as the
        closure and the executor)
    """

    def __init__(self, hand, client, implicit_cylinder=True):
        flags = pb.URDF_USE_INERTIA_FROM_FILE | SELF_COLLISION
        if implicit_cylinder:
            flags |= pb.URDF_USE_IMPLICIT_CYLINDER
        body = pb.loadURDF(str(hand.urdf_path), useFixedBase=True, physicsClientId=client,
                           flags=flags)
        self._attach(hand, body, client)
        exclude_pairs(self)
        friction = hand.friction
        for link in [-1] + list(range(pb.getNumJoints(self.body, physicsClientId=client))):
            pb.changeDynamics(self.body, link, lateralFriction=friction, restitution=0.0,
                              linearDamping=0.0, angularDamping=0.0, jointDamping=0.0,
                              physicsClientId=client)

    def _attach(self, hand, body, client):
        """Index the joints, motors, closing parameters and limits of ``hand`` in ``body``."""
        self.hand = hand
        self.client = client
        self.body = body
        self.index = pybullet_joint_index(body, client)
        self.names = list(hand.joint_names)
        self.joint_ids = np.array([self.index[n] for n in self.names])
        self.link_names = {self.index['link:' + link]: link
                           for link in hand.link_chains if 'link:' + link in self.index}
        self.link_names[-1] = hand.root_link
        self.motors = build_motors(hand)
        closing = hand.description['closing']
        self.speed = float(closing['speed'])
        self.lag_tol = float(closing.get('lag_tol', 0.04))
        self.hold_torque = float(closing.get('hold_torque', 5.0))
        limits = hand.limits
        self.lower = np.array([limits[n][0] for n in self.names])
        self.upper = np.array([limits[n][1] for n in self.names])

    def column(self, name):
        return self.names.index(name)

    def place(self, position, quaternion):
        pb.resetBasePositionAndOrientation(self.body, position, quaternion,
                                           physicsClientId=self.client)

    def reset(self, config):
        """Set every movable joint to ``config`` (missing joints: 0), at rest.

        Parameters
        ----------
        config : dict joint name -> value

        Returns
        -------
        (n_joints,) float, the joint vector in ``names`` order (clipped to the limits)
        """
        q = np.clip([float(config.get(n, 0.0)) for n in self.names], self.lower, self.upper)
        for j, value in zip(self.joint_ids, q):
            pb.resetJointState(self.body, int(j), float(value), 0.0, physicsClientId=self.client)
        self.command(q, np.full(len(q), self.hold_torque))
        return q

    def command(self, targets, forces):
        """Position-control every movable joint towards ``targets`` with at most ``forces``."""
        pb.setJointMotorControlArray(self.body, self.joint_ids.tolist(), pb.POSITION_CONTROL,
                                     targetPositions=list(map(float, targets)),
                                     forces=list(map(float, forces)),
                                     positionGains=[1.0] * len(targets),
                                     velocityGains=[1.0] * len(targets),
                                     physicsClientId=self.client)

    def step(self):
        """One simulation step of the client (subclasses add what must precede a step)."""
        pb.stepSimulation(physicsClientId=self.client)

    def positions(self):
        """(n_joints,) float, current joint values in ``names`` order."""
        states = pb.getJointStates(self.body, self.joint_ids.tolist(), physicsClientId=self.client)
        return np.array([s[0] for s in states])


def exclude_pairs(hb):
    """Turn off collisions between the link pairs the hand's ``self_collision_exclude`` lists
    (fingers that pass beside each other on the real hand, closer than Bullet's contact margin)."""
    index = {name: link for link, name in hb.link_names.items()}
    for a, b in hb.hand.description.get('self_collision_exclude', []) or []:
        if a in index and b in index:
            pb.setCollisionFilterPair(hb.body, hb.body, index[a], index[b], 0,
                                      physicsClientId=hb.client)
