"""Which grasps can the executor's arm carry out at an object pose? The ranker's filter.

The same arm, mount, table and checks as step 3 of the lift protocol
(:func:`graspq_core.execution.feasibility.feasible`: IK of the pre-grasp, grasp and lifted poses,
robot clear of the table), on the pose the
ranker ranks for, without tracking or positioning noise. A grasp this check passes starts its
tries at once from the joints it returns.
"""

from dataclasses import dataclass

import numpy as np

from graspq_core.execution.feasibility import feasible
from graspq_core.execution.protocol.steps import lift_height


@dataclass
class Reach:
    """The verdict of one grasp.

    reason : 'ok' | 'ik_failed' | 'table_collision'
    q_pre, q_grasp : (7,) float or None, rad, the arm joints at the pre-grasp and grasp poses
    grasp : (4, 4) float, world <- hand base at the grasp pose
    """

    reason: str
    q_pre: np.ndarray
    q_grasp: np.ndarray
    grasp: np.ndarray


class ReachabilityChecker:
    """The executor's robot (arm, hand on its flange, table) as a checker of grasp poses.

    Parameters
    ----------
    obj : ObjectModel; hand : HandModel or name
    config : execution config Section, dict of overrides or None (the defaults)
    """

    def __init__(self, obj, hand, config=None):
        from graspq_core.execution.arm import ArmKinematics
        from graspq_core.simulation.world import World
        self.world = World.create(obj, hand, config)
        self.kin = ArmKinematics(self.world.urdf_path, self.world.cfg.arm)
        self.lift = lift_height(obj, self.world.cfg)

    def check(self, candidate, world_from_object, clearance=0.0):
        """The :class:`Reach` of a candidate (hand base pose in the object frame) when the
        object is at ``world_from_object`` ((4, 4), the executor's world frame)."""
        grasp = np.asarray(world_from_object, float) @ candidate.pose.matrix()
        reason, q_pre, q_grasp = feasible(self.world, self.kin, grasp, candidate.preshape,
                                          clearance=clearance, lift=self.lift)
        return Reach(reason, q_pre, q_grasp, grasp)

    def close(self):
        """Disconnect the world's and the kinematics' pybullet clients."""
        self.world.close()
        self.kin.close()
