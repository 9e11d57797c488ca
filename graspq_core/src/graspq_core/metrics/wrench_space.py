"""Group C: primitive wrenches, their convex hull CW, force closure, QC1 and QC2.

Each friction cone is linearised with m unit edge forces f = (n + mu (cos a t + sin a o)) / |.|,
a = 2 pi k / m; the primitive wrench of an edge is w = (f, (c - p) x f / rho). CW is the convex hull
of all n_c m primitive wrenches (the L1 grasp wrench space of Ferrari and Canny). One Qhull call
per grasp gives both QC1 (its facet offsets) and QC2 (its volume).
"""

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from graspq_core.metrics.frames import contact_frames

#: The origin must be farther than this from every facet of CW to be "strictly inside".
FORCE_CLOSURE_TOL = 1e-10
#: A wrench set whose centred singular values fall below this fraction of the largest is flat.
FLAT_TOL = 1e-9
#: Qhull options tried first: no pre-merging ('Q0') is several times faster than scipy's default
#: ('Qx' in 6-D) on primitive wrenches, whose cone edges are coplanar in groups of m, and gives the
#: same facets to machine precision when it succeeds; when Qhull reports a precision error, or a
#: facet leaves an input wrench outside, the default options are used instead.
FAST_OPTIONS = 'Q0'
# How far (wrench units) an input wrench may lie outside a facet of a hull we accept.
_CONTAINMENT_TOL = 1e-9


def edge_forces(frames, friction, cone_edges):
    """Unit edge forces of the linearised friction cones.

    Parameters
    ----------
    frames : (..., n, 3, 3) float, contact frames [n t o] as columns
    friction : (...) float or float, mu >= 0
    cone_edges : int, m

    Returns
    -------
    (..., n, m, 3) float, unit
    """
    angles = 2.0 * np.pi * np.arange(cone_edges) / cone_edges
    mu = np.asarray(friction, dtype=float)[..., None]                           # (..., 1)
    local = np.stack(np.broadcast_arrays(np.ones_like(mu), mu * np.cos(angles),
                                         mu * np.sin(angles)), axis=-1)         # (..., m, 3)
    local = local / np.sqrt(1.0 + mu * mu)[..., None]
    return np.einsum('...iab,...kb->...ika', frames, local)


def wrenches_from_frames(points, frames, center, distance_max, friction, cone_edges):
    """Primitive wrenches from contact frames; see :func:`primitive_wrenches`."""
    points = np.asarray(points, dtype=float)
    forces = edge_forces(frames, friction, cone_edges)                       # (..., n, m, 3)
    rho = np.asarray(distance_max, dtype=float)[..., None, None, None]
    arm = (points - np.asarray(center, dtype=float)[..., None, :])[..., :, None, :]
    torques = np.cross(arm, forces) / rho
    w = np.concatenate([forces, torques], axis=-1)                           # (..., n, m, 6)
    return w.reshape(w.shape[:-3] + (-1, 6))


def primitive_wrenches(points, normals, center, distance_max, friction=0.4, cone_edges=8,
                       tangents=None):
    """Primitive wrenches of point contacts with linearised Coulomb friction.

    Parameters
    ----------
    points : (..., n, 3) float, metres
    normals : (..., n, 3) float, into the object (normalised here)
    center : (..., 3) float, metres, torque reference point p
    distance_max : (...) float or float, metres, torque scale rho
    friction : float, mu >= 0
    cone_edges : int, m >= 3
    tangents : (..., n, 3) float or None
        First tangent per contact; None for the canonical one (see :mod:`.frames`).

    Returns
    -------
    (..., n m, 6) float: rows (f, (c - p) x f / rho), contact-major.
    """
    normals = np.asarray(normals, dtype=float)
    normals = normals / np.linalg.norm(normals, axis=-1, keepdims=True)
    frames = contact_frames(points, normals, center, distance_max, tangents, cone_edges)
    return wrenches_from_frames(points, frames, center, distance_max, friction, cone_edges)


def is_flat(wrenches):
    """Whether each wrench set spans fewer than 6 dimensions (as an affine set).

    Parameters
    ----------
    wrenches : (..., k, 6) float

    Returns
    -------
    (...) bool
    """
    w = np.asarray(wrenches, dtype=float)
    if w.shape[-2] < 7:
        return np.ones(w.shape[:-2], dtype=bool)
    s = np.linalg.svd(w - w.mean(axis=-2, keepdims=True), compute_uv=False)
    return s[..., 5] <= FLAT_TOL * s[..., 0]


def wrench_hull(wrenches, flat=None):
    """Force closure, QC1 and the hull volume of one wrench set, from one Qhull call.

    Parameters
    ----------
    wrenches : (k, 6) float
    flat : bool or None
        The result of :func:`is_flat` if already known.

    Returns
    -------
    force_closure : bool, the origin strictly inside CW
    qc1 : float, smallest origin-to-facet distance / sqrt(2) when in force closure, else 0
    volume : float, 6-D volume of CW (0 for a flat set)
    """
    if flat is None:
        flat = bool(is_flat(wrenches))
    if flat:
        return False, 0.0, 0.0
    hull = _hull(wrenches)
    if hull is None:
        # Qhull refuses sets that are flat within its own precision: treat them as flat.
        return False, 0.0, 0.0
    # Facet equations are unit normal . x + offset <= 0 inside, so -offset is the origin's distance.
    distance = -hull.equations[:, -1].max()
    closure = bool(distance > FORCE_CLOSURE_TOL)
    return closure, (distance / np.sqrt(2.0) if closure else 0.0), float(hull.volume)


def _hull(wrenches):
    try:
        hull = ConvexHull(wrenches, qhull_options=FAST_OPTIONS)
        lifted = np.empty((len(wrenches), 7))
        lifted[:, :6] = wrenches
        lifted[:, 6] = 1.0
        if (hull.equations @ lifted.T).max() <= _CONTAINMENT_TOL:
            return hull
    except QhullError:
        pass
    try:
        return ConvexHull(wrenches)
    except QhullError:
        return None


def hull_volume(wrenches):
    """6-D volume of the convex hull of a wrench set (0 when it is flat).

    Parameters
    ----------
    wrenches : (k, 6) float

    Returns
    -------
    float
    """
    return wrench_hull(np.asarray(wrenches, dtype=float))[2]
