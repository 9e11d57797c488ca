"""Can the arm execute a grasp? Step 3 of the lift protocol, used by campaigns and the ranker.

A grasp pose is feasible when inverse kinematics reaches it, its pre-grasp (``protocol.
pregrasp_distance`` back along the approach axis) and, when asked, its lifted pose (``lift`` m
straight up) within the reach tolerances, and neither the arm nor the hand touches the table at
the pre-grasp or grasp pose (optionally with a clearance). Where the fingers go while closing is
not checked here: the closing model has the table (:mod:`graspq_core.closure`), so fingers that
strike it stall on it in the static closure as in the executed close.
"""

import numpy as np

#: Results of :func:`feasible` besides 'ok'.
INFEASIBLE = ('ik_failed', 'table_collision')


def translate_z(z):
    """(4, 4) float: a translation by ``z`` m along the local z axis (the hand's approach)."""
    matrix = np.eye(4)
    matrix[2, 3] = z
    return matrix


def feasible(world, kin, grasp, preshape=None, pregrasp_distance=None, clearance=0.0, lift=0.0):
    """Step 3's check for a grasp pose: reachable by IK and clear of the table.

    Leaves the arm in its initial pose.

    Parameters
    ----------
    world : World (with its arm); kin : ArmKinematics
    grasp : (4, 4) float, world <- hand base at the grasp pose
    preshape : dict or None, the hand's joints during the check (None: as they are)
    pregrasp_distance : float or None (default ``protocol.pregrasp_distance``), m
    clearance : float, m, the robot must stay this far from the table (0: not penetrating)
    lift : float, m, also reach the grasp pose raised by this much (0: not checked)

    Returns
    -------
    reason : 'ok' | 'ik_failed' | 'table_collision'
    q_pre, q_grasp : (7,) float or None, arm joints at the pre-grasp and grasp poses
    """
    p = world.cfg.protocol
    d = float(p.pregrasp_distance if pregrasp_distance is None else pregrasp_distance)
    q_init = np.asarray(world.cfg.arm.initial_joints, float)
    q_pre, ok_pre, _ = kin.solve(grasp @ translate_z(-d))
    if not ok_pre:
        return 'ik_failed', None, None
    q_grasp, ok_grasp, _ = kin.solve(grasp, q_pre)
    if not ok_grasp:
        return 'ik_failed', None, None
    if lift > 0 and not kin.solve(translate_z(float(lift)) @ grasp, q_grasp)[1]:
        return 'ik_failed', None, None
    reason = 'ok'
    if preshape is not None:
        world.mhand.reset(world.mhand.configuration(preshape))
    for q in (q_grasp, q_pre):
        world.set_arm(q, teleport_hand=True)
        if world.robot_touches(world.table, float(clearance)):
            reason = 'table_collision'
            break
    world.set_arm(q_init, teleport_hand=True)
    return reason, q_pre, q_grasp
