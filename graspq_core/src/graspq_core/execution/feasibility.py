"""Can the arm execute a grasp? Step 3 of the lift protocol, used by campaigns to pick candidates.

A grasp pose is feasible when inverse kinematics reaches it, its pre-grasp (``protocol.
pregrasp_distance`` back along the approach axis) and, when asked, its lifted pose (``lift`` m
straight up) within the reach tolerances, and neither the arm nor the hand touches the table at
the pre-grasp or grasp pose (optionally with a clearance). When the static
closure's closed joints are known, the fingers swept from the preshape to them at the grasp pose
may not go deeper than ``protocol.sweep_penetration`` into the table: the static closure has no
table, and fingers that wrap under a resting object would strike it, on a real robot too.
"""

import numpy as np

#: Results of :func:`feasible` besides 'ok'.
INFEASIBLE = ('ik_failed', 'table_collision')


def translate_z(z):
    """(4, 4) float: a translation by ``z`` m along the local z axis (the hand's approach)."""
    matrix = np.eye(4)
    matrix[2, 3] = z
    return matrix


def feasible(world, kin, grasp, preshape=None, pregrasp_distance=None, clearance=0.0,
             closed=None, lift=0.0):
    """Step 3's check for a grasp pose: reachable by IK and clear of the table.

    Leaves the arm in its initial pose.

    Parameters
    ----------
    world : World; kin : ArmKinematics
    grasp : (4, 4) float, world <- hand base at the grasp pose
    preshape : dict or None, the hand's joints during the check (None: as they are)
    pregrasp_distance : float or None (default ``protocol.pregrasp_distance``), m
    clearance : float, m, the robot must stay this far from the table (0: not penetrating)
    closed : dict or None, joint name -> value the static closure closed to (the candidate's
        ``closed_joints``): checked by the finger sweep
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
    if reason == 'ok' and preshape is not None and closed:
        reason = finger_sweep(world, q_grasp, preshape, closed)
    world.set_arm(q_init, teleport_hand=True)
    return reason, q_pre, q_grasp


def finger_sweep(world, q_grasp, preshape, closed, samples=4):
    """'table_collision' when the fingers, swept linearly from the preshape to the static
    closure's closed joints with the arm at ``q_grasp``, go into the table; else 'ok'."""
    mh = world.mhand
    q_open = mh.configuration(preshape)
    q_closed = mh.configuration({**dict(preshape), **dict(closed)})
    depth = -float(world.cfg.protocol.get('sweep_penetration', 0.002))
    world.set_arm(q_grasp, teleport_hand=True)
    reason = 'ok'
    for s in np.linspace(0.0, 1.0, samples + 1)[1:]:
        mh.reset(q_open + s * (q_closed - q_open))
        if world.robot_touches(world.table, depth, hand_only=True):
            reason = 'table_collision'
            break
    mh.reset(q_open)
    return reason
