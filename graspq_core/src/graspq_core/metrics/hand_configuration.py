"""Group D: the hand configuration (QD1 joint posture, QD2 inverse condition number of G_J)."""

import numpy as np

from graspq_core.metrics.grasp_matrix import rank_tolerance


def posture_metric(position, lower, upper):
    """QD1 = 1 - (1 / n_q) sum ((y_i - a_i) / R_i)^2 (thesis eq. 2.33).

    a_i is the mid-range position and R_i the distance from a_i to the limit on the side of y_i;
    with a_i the midpoint both sides are (upper - lower) / 2. Positions beyond a limit (physics
    engines overshoot slightly) count as at that limit, so QD1 stays in [0, 1].

    Parameters
    ----------
    position, lower, upper : (..., n_q) float, radians or metres, lower < upper

    Returns
    -------
    (...) float in [0, 1]: 1 with every joint mid-range, 0 with every joint at a limit
    """
    position = np.asarray(position, dtype=float)
    lower = np.asarray(lower, dtype=float)
    upper = np.asarray(upper, dtype=float)
    mid = 0.5 * (lower + upper)
    half = 0.5 * (upper - lower)
    y = np.clip(position, lower, upper)
    return 1.0 - np.mean(((y - mid) / half) ** 2, axis=-1)


def hand_jacobian(points, frames, joint_origin, joint_axis, joint_revolute, contact_joints):
    """Hand Jacobian J of point contacts with friction (thesis eq. 2.13, 2.14, 2.19).

    Rows 3i..3i+2 are R_i^T d_ij, with d_ij = z_j x (c_i - zeta_j) for a revolute joint, z_j for a
    prismatic one, and 0 for a joint that does not move contact i.

    Parameters
    ----------
    points : (..., n, 3) float, metres
    frames : (..., n, 3, 3) float, contact frames [n t o] as columns
    joint_origin : (..., n_q, 3) float, metres, a point zeta_j on each joint axis
    joint_axis : (..., n_q, 3) float, unit, z_j
    joint_revolute : (..., n_q) bool
    contact_joints : (..., n, n_q) bool, True where joint j moves contact i

    Returns
    -------
    (..., 3 n, n_q) float: metres per radian (revolute columns), dimensionless (prismatic ones)
    """
    points = np.asarray(points, dtype=float)
    origin = np.asarray(joint_origin, dtype=float)
    axis = np.asarray(joint_axis, dtype=float)
    arm = points[..., :, None, :] - origin[..., None, :, :]                    # (..., n, n_q, 3)
    axis = np.broadcast_to(axis[..., None, :, :], arm.shape)
    revolute = np.asarray(joint_revolute, dtype=bool)[..., None, :, None]
    d = np.where(revolute, np.cross(axis, arm), axis)
    d = d * np.asarray(contact_joints, dtype=bool)[..., None]
    local = np.einsum('...iab,...ija->...ibj', frames, d)                        # R_i^T d_ij
    return local.reshape(local.shape[:-3] + (3 * points.shape[-2], local.shape[-1]))


def grasp_jacobian_from_svd(u, s, vt, jacobian):
    """G_J = (G^+)^T J, with G = U diag(s) V^T already decomposed.

    Parameters
    ----------
    u : (..., 6, k) float, s : (..., k) float, vt : (..., k, 3 n) float, the thin SVD of G
    jacobian : (..., 3 n, n_q) float

    Returns
    -------
    (..., 6, n_q) float
    """
    keep = s > rank_tolerance(s, vt.shape[-1])[..., None]
    inverse = np.where(keep, 1.0 / np.where(keep, s, 1.0), 0.0)
    return u @ (inverse[..., :, None] * (vt @ jacobian))


def inverse_condition(matrix):
    """sigma_min / sigma_max over the min(rows, columns) singular values (0 for a zero matrix).

    Parameters
    ----------
    matrix : (..., r, c) float

    Returns
    -------
    (...) float in [0, 1]
    """
    s = np.linalg.svd(matrix, compute_uv=False)
    top = s[..., 0]
    return np.where(top > 0, s[..., -1] / np.where(top > 0, top, 1.0), 0.0)
