"""Random variations of a hand pose and their distance to the reference (thesis 4.3.1).

A variation moves the hand along and about its **own** axes (the hand base frame, +z = approach):
``T_variation = T_reference @ T_delta`` with ``T_delta`` a translation drawn per axis from
N(0, sigma_t) and a rotation whose rotation vector is drawn per axis from N(0, sigma_r), about the
hand frame origin. Defaults are the thesis's 1 cm and 0.1 rad.

The distance of a variation to its reference combines the translation and the rotation angle:
``d = sqrt(|dt|^2 + (L * dtheta)^2)`` in metres with ``L = sigma_t / sigma_r`` (0.1 m/rad by
default), so that one standard deviation of translation weighs as much as one of rotation.
"""

import numpy as np
from scipy.spatial.transform import Rotation

from graspq_core.errors import InputError
from graspq_core.types import Pose

SIGMA_TRANSLATION = 0.01   # m, per axis (thesis 4.3.1)
SIGMA_ROTATION = 0.1       # rad, per axis (thesis 4.3.1)


def _check_pose(pose):
    position = np.asarray(getattr(pose, 'position', None), dtype=float)
    quaternion = np.asarray(getattr(pose, 'quaternion', None), dtype=float)
    if position.shape != (3,) or quaternion.shape != (4,) or not (
            np.all(np.isfinite(position)) and np.all(np.isfinite(quaternion))):
        raise InputError('reference pose must have a finite (3,) position and (4,) quaternion')
    if not np.isclose(np.linalg.norm(quaternion), 1.0, atol=1e-6):
        raise InputError('reference pose quaternion must be unit length')
    return position, quaternion


def perturb_pose(pose, n=50, sigma_translation=SIGMA_TRANSLATION, sigma_rotation=SIGMA_ROTATION,
                 seed=0):
    """Gaussian variations of a hand pose.

    Parameters
    ----------
    pose : types.Pose
        The reference pose of the hand base frame (in ``pose.frame_id``, e.g. ``'object'``).
    n : int
        Number of variations.
    sigma_translation : float, metres
        Standard deviation of the translation along each hand axis.
    sigma_rotation : float, radians
        Standard deviation of each rotation-vector component about the hand axes.
    seed : int or numpy.random.Generator

    Returns
    -------
    poses : list of n types.Pose
        The variations, same ``frame_id`` as ``pose``.
    distances : (n,) float, metres
        :func:`pose_distance` of each variation to ``pose``.
    """
    if int(n) != n or n < 0:
        raise InputError(f'number of variations must be a non-negative integer, got {n}')
    if sigma_translation < 0 or sigma_rotation < 0:
        raise InputError('perturbation standard deviations must be non-negative')
    position, quaternion = _check_pose(pose)
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    n = int(n)
    shifts = rng.normal(0.0, sigma_translation, size=(n, 3))
    rotvecs = rng.normal(0.0, sigma_rotation, size=(n, 3))
    reference = Rotation.from_quat(quaternion)
    # right-multiplication: the delta is expressed in the hand frame
    rotations = reference * Rotation.from_rotvec(rotvecs)
    positions = position + reference.apply(shifts)
    quats = rotations.as_quat()
    poses = [Pose(positions[i].copy(), quats[i].copy(), pose.frame_id) for i in range(n)]
    scale = sigma_translation / sigma_rotation if sigma_rotation > 0 else 0.0
    distances = np.sqrt(np.sum(shifts ** 2, axis=1)
                        + (scale * np.linalg.norm(rotvecs, axis=1)) ** 2)
    return poses, distances


def pose_distance(a, b, length_scale=SIGMA_TRANSLATION / SIGMA_ROTATION):
    """Distance between two poses.

    Parameters
    ----------
    a, b : types.Pose
        Poses in the same frame.
    length_scale : float, metres per radian
        Weight of the rotation angle.

    Returns
    -------
    distance : float, metres
        ``sqrt(|p_a - p_b|^2 + (length_scale * angle)^2)``.
    translation : float, metres
    angle : float, radians, in [0, pi]
    """
    pa, qa = _check_pose(a)
    pb, qb = _check_pose(b)
    translation = float(np.linalg.norm(pa - pb))
    angle = float((Rotation.from_quat(qa).inv() * Rotation.from_quat(qb)).magnitude())
    return float(np.hypot(translation, length_scale * angle)), translation, angle
