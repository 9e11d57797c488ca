"""Group C: primitive wrenches, their convex hull CW, force closure, QC1 and QC2.

Each friction cone is linearised with m unit edge forces f = (n + mu (cos a t + sin a o)) / |.|,
a = 2 pi k / m; the primitive wrench of an edge is w = (f, (c - p) x f / rho). CW is the convex hull
of all n_c m primitive wrenches (the L1 grasp wrench space of Ferrari and Canny). One Qhull call
per grasp gives both QC1 (its facet offsets) and QC2 (its volume).

The hull of k wrenches in 6-D can have of the order of k^3 facets (800 wrenches of contacts spread
over a sphere: 300,000 facets, 7 s), so large sets take another road. Up to
:data:`FULL_HULL_MAX_WRENCHES` wrenches the whole hull is built. Above, force closure and QC1 come
from an exact active-set search that only ever builds the hull of a subset S: the facet of hull(S)
nearest the origin (or the one the origin lies beyond) is checked against every wrench; when none
lies beyond it, that facet is a facet of CW too, and as hull(S) lies inside CW it is CW's nearest
facet, so QC1 and force closure are exact. Otherwise the wrenches farthest beyond it join S. The
volume (QC2) needs every facet and is not computed there (NaN). A subset that outgrows
:data:`ACTIVE_MAX_WRENCHES` is refused with :class:`WrenchHullError`, and so is a set Qhull cannot
build a hull of (precision): neither is read as "no force closure".
"""

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from graspq_core.errors import InputError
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
#: Wrench sets up to this size get their whole hull (force closure, QC1 and the volume for QC2);
#: 64 contacts with 8-edge cones, at most a few seconds.
FULL_HULL_MAX_WRENCHES = 512
#: The active-set search gives up (an error, not a guess) when its subset grows past this.
ACTIVE_MAX_WRENCHES = 512
# Wrenches added to the active set per round, and the starting directions.
_ACTIVE_STEP = 48
_ACTIVE_DIRECTIONS = 64
# Facet-by-wrench products are taken in blocks of this many facets (bounded memory).
_FACET_BLOCK = 4096


class WrenchHullError(InputError):
    """The hull of a wrench set could not be built (Qhull precision) or is beyond the caps."""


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
    """Force closure, QC1 and the hull volume of one wrench set.

    Parameters
    ----------
    wrenches : (k, 6) float
    flat : bool or None
        The result of :func:`is_flat` if already known.

    Returns
    -------
    force_closure : bool, the origin strictly inside CW
    qc1 : float, smallest origin-to-facet distance / sqrt(2) when in force closure, else 0
    volume : float, 6-D volume of CW (0 for a flat set; NaN above FULL_HULL_MAX_WRENCHES)

    Raises
    ------
    WrenchHullError
        When Qhull cannot build the hull of a set that is not flat, or the active set outgrows
        ACTIVE_MAX_WRENCHES.
    """
    wrenches = np.asarray(wrenches, dtype=float)
    if flat is None:
        flat = bool(is_flat(wrenches))
    if flat:
        return False, 0.0, 0.0
    if len(wrenches) > FULL_HULL_MAX_WRENCHES:
        closure, qc1 = _active_set(wrenches)
        return closure, qc1, float('nan')
    hull = _hull(wrenches)
    if hull is None:
        raise WrenchHullError(f'Qhull could not build the hull of {len(wrenches)} wrenches '
                              '(precision); QC1, QC2 and force closure are undefined')
    # Facet equations are unit normal . x + offset <= 0 inside, so -offset is the origin's distance.
    distance = -hull.equations[:, -1].max()
    closure = bool(distance > FORCE_CLOSURE_TOL)
    return closure, (distance / np.sqrt(2.0) if closure else 0.0), float(hull.volume)


def _contains(equations, wrenches, tol=_CONTAINMENT_TOL):
    """Whether every wrench lies inside every facet (within ``tol``), in blocks of facets."""
    lifted = np.empty((len(wrenches), 7))
    lifted[:, :6] = wrenches
    lifted[:, 6] = 1.0
    for start in range(0, len(equations), _FACET_BLOCK):
        if (equations[start:start + _FACET_BLOCK] @ lifted.T).max() > tol:
            return False
    return True


def _hull(wrenches):
    try:
        hull = ConvexHull(wrenches, qhull_options=FAST_OPTIONS)
        if _contains(hull.equations, wrenches):
            return hull
    except QhullError:
        pass
    try:
        return ConvexHull(wrenches)
    except QhullError:
        return None


def _active_set(wrenches):
    """(force_closure, qc1) of a large wrench set by the exact active-set search (module doc)."""
    k = len(wrenches)
    directions = np.vstack([np.eye(6), -np.eye(6),
                            np.random.default_rng(0).normal(size=(_ACTIVE_DIRECTIONS, 6))])
    active = np.zeros(k, dtype=bool)
    active[np.argmax(wrenches @ directions.T, axis=0)] = True
    while True:
        if active.sum() > ACTIVE_MAX_WRENCHES:
            raise WrenchHullError(
                f'the wrench hull of {k} wrenches is too complex: more than '
                f'{ACTIVE_MAX_WRENCHES} of them bound it near the origin (use fewer contacts or '
                'cone edges)')
        hull = _hull(wrenches[active])
        if hull is None:
            # the subset is flat (to Qhull's precision) though the whole set is not: widen it
            # with the wrenches farthest from its affine span
            _widen(wrenches, active)
            continue
        facet = hull.equations[int(np.argmax(hull.equations[:, -1]))]
        beyond = wrenches @ facet[:6] + facet[6]
        beyond[active] = -np.inf
        outside = np.flatnonzero(beyond > _CONTAINMENT_TOL)
        if outside.size == 0:
            distance = -float(facet[6])
            closure = distance > FORCE_CLOSURE_TOL
            return closure, (distance / np.sqrt(2.0) if closure else 0.0)
        active[outside[np.argsort(-beyond[outside])[:_ACTIVE_STEP]]] = True


def _widen(wrenches, active):
    subset = wrenches[active]
    mean = subset.mean(axis=0)
    _, s, vt = np.linalg.svd(subset - mean, full_matrices=True)
    rank = int(np.sum(s > FLAT_TOL * s[0])) if len(s) and s[0] > 0 else 0
    normal_space = vt[rank:]
    off = np.linalg.norm((wrenches - mean) @ normal_space.T, axis=1)
    off[active] = -np.inf
    active[np.argsort(-off)[:_ACTIVE_STEP]] = True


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
