"""Pose and direction helpers shared by the geometric modules.

Rotations are built with :class:`scipy.spatial.transform.Rotation`; quaternions are ``(x, y, z, w)``
and transforms are ``(4, 4)`` homogeneous matrices mapping body coordinates into the parent frame.
"""

import numpy as np
from scipy.spatial.transform import Rotation

from graspq_core.types import Pose


def unit(vectors, axis=-1):
    """Normalise vectors to unit length.

    Parameters
    ----------
    vectors : (..., 3) float
    axis : int
        The axis that holds the components.

    Returns
    -------
    (..., 3) float, unit length; zero vectors stay zero.
    """
    vectors = np.asarray(vectors, dtype=float)
    norm = np.linalg.norm(vectors, axis=axis, keepdims=True)
    return np.divide(vectors, norm, out=np.zeros_like(vectors), where=norm > 0)


def transform(rotation=None, translation=None):
    """Build a homogeneous transform.

    Parameters
    ----------
    rotation : (3, 3) float or None
    translation : (3,) float, metres, or None

    Returns
    -------
    (4, 4) float
    """
    matrix = np.eye(4)
    if rotation is not None:
        matrix[:3, :3] = rotation
    if translation is not None:
        matrix[:3, 3] = translation
    return matrix


def transform_points(matrix, points):
    """Apply a homogeneous transform to points.

    Parameters
    ----------
    matrix : (4, 4) float
    points : (n, 3) float

    Returns
    -------
    (n, 3) float
    """
    points = np.asarray(points, dtype=float)
    return points @ matrix[:3, :3].T + matrix[:3, 3]


def perpendicular(vectors):
    """A unit vector perpendicular to each input vector, chosen deterministically.

    The reference is the coordinate axis least aligned with each vector (ties go to the lower axis),
    so the result changes only when that choice flips.

    Parameters
    ----------
    vectors : (n, 3) float, non-zero

    Returns
    -------
    (n, 3) float, unit, ``perpendicular(v) . v == 0``
    """
    vectors = unit(np.atleast_2d(vectors))
    reference = np.eye(3)[np.argmin(np.abs(vectors), axis=1)]
    return unit(np.cross(vectors, reference))


def frames_from_z(z_axes, rolls=0.0):
    """Rotation matrices whose +z column is given, turned by ``rolls`` about that axis.

    Parameters
    ----------
    z_axes : (n, 3) float, non-zero
    rolls : float or (n,) float, radians, right-handed about +z, measured from the x axis that
        :func:`perpendicular` picks

    Returns
    -------
    (n, 3, 3) float, proper rotations
    """
    z = unit(np.atleast_2d(z_axes))
    x0 = perpendicular(z)
    y0 = np.cross(z, x0)
    rolls = np.broadcast_to(np.asarray(rolls, dtype=float), (len(z),))
    c, s = np.cos(rolls)[:, None], np.sin(rolls)[:, None]
    x = c * x0 + s * y0
    y = np.cross(z, x)
    return np.stack([x, y, z], axis=2)


def directions_in_cone(axes, alphas, azimuths):
    """Directions at angle ``alphas`` from ``axes``, turned by ``azimuths`` about them.

    Parameters
    ----------
    axes : (n, 3) float, non-zero, cone axes
    alphas : (n,) float, radians, angle from the axis
    azimuths : (n,) float, radians, measured from :func:`perpendicular` of the axis

    Returns
    -------
    (n, 3) float, unit, ``arccos(d . axis) == alpha``
    """
    frames = frames_from_z(axes, azimuths)
    alphas = np.asarray(alphas, dtype=float)[:, None]
    return np.cos(alphas) * frames[:, :, 2] + np.sin(alphas) * frames[:, :, 0]


def sample_cone(axes, alpha_max, rng):
    """Random directions uniform over the spherical cap of half-angle ``alpha_max`` about each axis.

    Uniform over solid angle: ``cos(alpha)`` is uniform in ``[cos(alpha_max), 1]``.

    Parameters
    ----------
    axes : (n, 3) float
    alpha_max : float, radians, in ``[0, pi]``
    rng : numpy.random.Generator

    Returns
    -------
    directions : (n, 3) float, unit
    alphas : (n,) float, radians
    azimuths : (n,) float, radians
    """
    n = len(np.atleast_2d(axes))
    cos_alpha = rng.uniform(np.cos(alpha_max), 1.0, n)
    alphas = np.arccos(np.clip(cos_alpha, -1.0, 1.0))
    azimuths = rng.uniform(0.0, 2.0 * np.pi, n)
    return directions_in_cone(axes, alphas, azimuths), alphas, azimuths


def matrix_to_pose(matrix, frame_id='world'):
    """:class:`graspq_core.types.Pose` of a ``(4, 4)`` transform."""
    return Pose.from_matrix(matrix, frame_id)


def quaternion_from_matrix(rotation):
    """(4,) float ``(x, y, z, w)`` of a ``(3, 3)`` rotation matrix."""
    return Rotation.from_matrix(rotation).as_quat()


def angle_between(a, b):
    """Angles between paired vectors.

    Parameters
    ----------
    a, b : (n, 3) float

    Returns
    -------
    (n,) float, radians in ``[0, pi]``
    """
    dots = np.sum(unit(a) * unit(b), axis=-1)
    return np.arccos(np.clip(dots, -1.0, 1.0))
