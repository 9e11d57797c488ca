"""Contact frames R_i = [n t o] with a tangent pair fixed by the grasp itself.

The singular-value metrics do not depend on the tangent pair (G G^T does not), but a friction cone
linearised with m edges does: rotating t about n by anything but a multiple of 2 pi / m moves the
edges and changes QC1 and QC2 by up to a few per cent. So the tangent is never taken from the
world frame or from the caller: it is the first usable direction, projected onto the tangent plane,
of

1. the object reference point p seen from the contact, c_i -> p;
2. the contact centroid p_c seen from the contact, c_i -> p_c;
3. the m-fold angular moment of the other contacts seen from c_i in the tangent plane,
   sum_j |z_j| (z_j / |z_j|)^m with z_j the projected offsets as complex numbers: its argument / m
   is a direction modulo 2 pi / m, which is all a cone of m edges needs;
4. the principal axis of the other contacts in the tangent plane (sign: the side with the larger
   third moment);
5. a world axis (reached only when every contact lies on the normal line of contact i; such a
   wrench set is flat, so QC1 = QC2 = 0 whatever the tangent).

Each of 1-4 is a function of the grasp alone, so the edges move with a rigid motion, ignore the
order of contacts and scale with the grasp: QC1 and QC2 inherit those invariances. The one
exception cannot be avoided by any rule: a grasp whose neighbourhood of a contact has a rotational
symmetry about its normal that the m-edge cone lacks (a regular tetrahedron of contacts with normals
through its centre has three-fold symmetry, the 8-edge cone does not) admits no frame-independent
orientation, and there 1-4 all vanish and the edges follow the world axes of rule 5.
"""

import numpy as np

# A projected direction shorter than this fraction of distance_max has no usable direction.
TANGENT_TOL = 1e-6
# Rules 3 and 4 compare every contact with every other: they run over blocks of this many
# contacts, so their memory stays linear in the number of contacts.
_ROW_BLOCK = 128


def _project(v, normals):
    return v - np.sum(v * normals, axis=-1, keepdims=True) * normals


def _choose(current, ok, candidate, scale):
    """Fill the rows of ``current`` not ``ok`` yet from ``candidate`` where it is usable."""
    usable = np.linalg.norm(candidate, axis=-1) > TANGENT_TOL * scale
    take = ~ok & usable
    current = np.where(take[..., None], candidate, current)
    return current, ok | take


def _by_rows(rule, points, normals, *args):
    """``rule(points, normals, rows, *args)`` over blocks of contacts i, joined along i."""
    n = points.shape[-2]
    if n <= _ROW_BLOCK:
        return rule(points, normals, slice(None), *args)
    return np.concatenate([rule(points, normals, slice(start, start + _ROW_BLOCK), *args)
                           for start in range(0, n, _ROW_BLOCK)], axis=-2)


def _moment_tangent(points, normals, rows, cone_edges):
    diff = _project(points[..., None, :, :] - points[..., rows, None, :],
                    normals[..., rows, None, :])
    normals = normals[..., rows, :]
    e1 = _world_tangent(normals)
    e1 = e1 / np.linalg.norm(e1, axis=-1, keepdims=True)
    e2 = np.cross(normals, e1)
    z = (np.einsum('...ija,...ia->...ij', diff, e1)
         + 1j * np.einsum('...ija,...ia->...ij', diff, e2))                 # (..., n, n)
    size = np.abs(z)
    unit = np.where(size > 0, z / np.where(size > 0, size, 1.0), 0.0)
    moment = np.sum(size * unit ** cone_edges, axis=-1)                      # (..., n)
    angle = np.angle(moment) / cone_edges
    direction = np.cos(angle)[..., None] * e1 + np.sin(angle)[..., None] * e2
    return direction * np.abs(moment)[..., None]


def _principal_tangent(points, normals, rows):
    # Scatter of the other contacts about contact i, restricted to its tangent plane.
    diff = points[..., None, :, :] - points[..., rows, None, :]           # (..., r, n, 3)
    diff = _project(diff, normals[..., rows, None, :])
    scatter = np.einsum('...ija,...ijb->...iab', diff, diff)               # (..., n, 3, 3)
    values, vectors = np.linalg.eigh(scatter)
    axis = vectors[..., :, 2]                                             # largest eigenvalue
    skew = np.sum(np.einsum('...ija,...ia->...ij', diff, axis) ** 3, axis=-1)
    axis = np.where((skew < 0)[..., None], -axis, axis)
    # Scale by the root of the anisotropy: an isotropic spread has no principal axis.
    return axis * np.sqrt(np.maximum(values[..., 2] - values[..., 1], 0.0))[..., None]


def _world_tangent(normals):
    least = np.argmin(np.abs(normals), axis=-1)
    axes = np.eye(3)[least]
    return np.cross(normals, axes)


def canonical_tangents(points, normals, center, distance_max, cone_edges=8):
    """First tangent t_i of each contact frame, fixed by the grasp (see the module docstring).

    Parameters
    ----------
    points : (..., n, 3) float, metres
    normals : (..., n, 3) float, unit
    center : (..., 3) float, metres
    distance_max : (...) float or float, metres
    cone_edges : int, m (rule 3 gives a direction modulo 2 pi / m)

    Returns
    -------
    (..., n, 3) float, unit, orthogonal to ``normals``
    """
    points = np.asarray(points, dtype=float)
    normals = np.asarray(normals, dtype=float)
    center = np.asarray(center, dtype=float)
    scale = np.asarray(distance_max, dtype=float)[..., None]
    tangent = np.zeros_like(points)
    ok = np.zeros(points.shape[:-1], dtype=bool)
    tangent, ok = _choose(tangent, ok, _project(center[..., None, :] - points, normals), scale)
    if not ok.all():
        centroid = points.mean(axis=-2, keepdims=True)
        tangent, ok = _choose(tangent, ok, _project(centroid - points, normals), scale)
    if not ok.all():
        tangent, ok = _choose(tangent, ok,
                              _by_rows(_moment_tangent, points, normals, cone_edges), scale)
    if not ok.all():
        tangent, ok = _choose(tangent, ok, _by_rows(_principal_tangent, points, normals), scale)
    if not ok.all():
        tangent = np.where(ok[..., None], tangent, _world_tangent(normals))
    tangent = _project(tangent, normals)
    return tangent / np.linalg.norm(tangent, axis=-1, keepdims=True)


def contact_frames(points, normals, center, distance_max, tangents=None, cone_edges=8):
    """Rotation matrices R_i = [n_i t_i o_i] (columns) of the contact frames.

    Parameters
    ----------
    points : (..., n, 3) float, metres
    normals : (..., n, 3) float, unit, into the object
    center : (..., 3) float, metres
    distance_max : (...) float or float, metres
    tangents : (..., n, 3) float or None
        A first tangent per contact (projected onto the tangent plane and normalised); None for
        :func:`canonical_tangents`.
    cone_edges : int, m, the cone size the canonical tangent is chosen for

    Returns
    -------
    (..., n, 3, 3) float, orthonormal, det +1
    """
    normals = np.asarray(normals, dtype=float)
    if tangents is None:
        t = canonical_tangents(points, normals, center, distance_max, cone_edges)
    else:
        t = _project(np.asarray(tangents, dtype=float), normals)
        t = t / np.linalg.norm(t, axis=-1, keepdims=True)
    o = np.cross(normals, t)
    return np.stack([normals, t, o], axis=-1)
