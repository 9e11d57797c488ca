"""Group A: the grasp matrix G and its singular values (QA1, QA2, QA3).

G (6 x 3 n_c) maps the contact forces, expressed in the contact frames, to the object wrench with
torques about p divided by rho = distance_max: block i is [R_i ; S(c_i - p) R_i / rho] (point
contact with friction, thesis eq. 2.8 and 2.18). G G^T = sum_i [I ; S_i / rho][I ; S_i / rho]^T does
not contain R_i, so these metrics do not depend on the tangent pair.
"""

import numpy as np

from graspq_core.metrics.frames import contact_frames


def skew(v):
    """Cross-product matrices S(v) with S(v) x = v x x.

    Parameters
    ----------
    v : (..., 3) float

    Returns
    -------
    (..., 3, 3) float
    """
    v = np.asarray(v, dtype=float)
    zero = np.zeros(v.shape[:-1])
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    return np.stack([np.stack([zero, -z, y], -1),
                     np.stack([z, zero, -x], -1),
                     np.stack([-y, x, zero], -1)], -2)


def grasp_matrix_from_frames(points, frames, center, distance_max):
    """G from contact frames.

    Parameters
    ----------
    points : (..., n, 3) float, metres
    frames : (..., n, 3, 3) float, R_i = [n t o] as columns
    center : (..., 3) float, metres
    distance_max : (...) float or float, metres

    Returns
    -------
    (..., 6, 3 n) float, dimensionless
    """
    points = np.asarray(points, dtype=float)
    rho = np.asarray(distance_max, dtype=float)[..., None, None]
    arm = (points - np.asarray(center, dtype=float)[..., None, :]) / rho         # (..., n, 3)
    # S(r) R = [r x n, r x t, r x o]: cross each column of R with r.
    torque = np.cross(arm[..., :, None, :], np.swapaxes(frames, -1, -2))  # (..., n, col, 3)
    torque = np.swapaxes(torque, -1, -2)                                         # (..., n, 3, 3col)
    blocks = np.concatenate([frames, torque], axis=-2)                           # (..., n, 6, 3)
    n = points.shape[-2]
    return np.swapaxes(blocks, -3, -2).reshape(blocks.shape[:-3] + (6, 3 * n))


def grasp_matrix(points, normals, center, distance_max, tangents=None):
    """The grasp matrix G of point contacts with friction.

    Parameters
    ----------
    points : (..., n, 3) float, metres
    normals : (..., n, 3) float, unit, into the object
    center : (..., 3) float, metres, the torque reference point p
    distance_max : (...) float or float, metres, the torque scale rho
    tangents : (..., n, 3) float or None
        First tangent of each contact frame; None for the canonical one.

    Returns
    -------
    (..., 6, 3 n) float
    """
    frames = contact_frames(points, normals, center, distance_max, tangents)
    return grasp_matrix_from_frames(points, frames, center, distance_max)


def rank_tolerance(singular_values, n_columns):
    """Singular values at or below this count as zero (numpy's ``matrix_rank`` default).

    Parameters
    ----------
    singular_values : (..., k) float, descending
    n_columns : int, columns of the matrix (3 n_c for G)

    Returns
    -------
    (...) float: sigma_max * max(6, n_columns) * machine epsilon
    """
    return singular_values[..., 0] * max(6, n_columns) * np.finfo(float).eps


def singular_value_metrics(singular_values, n_columns):
    """QA1, QA2, QA3 from the singular values of G.

    Parameters
    ----------
    singular_values : (..., k) float, descending, k = min(6, 3 n_c)
    n_columns : int, 3 n_c

    Returns
    -------
    qa1, qa2, qa3 : (...) float each. QA1 = sigma_6 (0 when G has fewer than 6 singular values),
    QA2 = product of the singular values above :func:`rank_tolerance`, QA3 = sigma_6 / sigma_1.
    """
    s = np.asarray(singular_values, dtype=float)
    smin = s[..., 5] if s.shape[-1] >= 6 else np.zeros(s.shape[:-1])
    tol = rank_tolerance(s, n_columns)[..., None]
    qa2 = np.prod(np.where(s > tol, s, 1.0), axis=-1)
    qa2 = np.where(s[..., 0] > 0, qa2, 0.0)
    return smin, qa2, smin / s[..., 0]


def qa_metrics(points, normals, center, distance_max):
    """QA1, QA2, QA3 of one grasp or a stack of grasps with the same number of contacts.

    Parameters
    ----------
    points : (..., n, 3) float, metres
    normals : (..., n, 3) float, unit
    center : (..., 3) float, metres
    distance_max : (...) float or float, metres

    Returns
    -------
    qa1, qa2, qa3 : (...) float
    """
    g = grasp_matrix(points, normals, center, distance_max)
    return singular_value_metrics(np.linalg.svd(g, compute_uv=False), g.shape[-1])
