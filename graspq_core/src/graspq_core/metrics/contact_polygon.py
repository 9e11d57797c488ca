"""Group B: the contact centroid and the contact polygon (QB1, QB2, QB3).

The polygon is built from the contact points projected onto their least-squares plane; with more
than three contacts it is the convex polygon of the projections (contacts inside it or on its edges
are not vertices). A polygon whose vertices are all within ``COLLINEAR_TOL`` of a line (relative
to its size) is degenerate: area 0 and QB3 0, the thesis's "degenerates into a line".
"""

from typing import Any

import numpy as np

#: A vertex whose two edges have |cross| <= this * (polygon diameter)^2 is not a corner.
COLLINEAR_TOL = 1e-10


def centroid_metric(points, center, distance_max):
    """QB1 = 1 - |p - p_c| / distance_max, p_c the mean of the contact points.

    Parameters
    ----------
    points : (..., n, 3) float, metres
    center : (..., 3) float, metres
    distance_max : (...) float or float, metres

    Returns
    -------
    (...) float (negative when p_c is farther than distance_max from p)
    """
    points = np.asarray(points, dtype=float)
    gap = np.linalg.norm(points.mean(axis=-2) - np.asarray(center, dtype=float), axis=-1)
    return 1.0 - gap / np.asarray(distance_max, dtype=float)


def plane_coordinates(points):
    """2-D coordinates of points projected onto their least-squares plane.

    Parameters
    ----------
    points : (..., n, 3) float, metres

    Returns
    -------
    (..., n, 2) float, metres, in an orthonormal basis of the plane centred on the centroid
    """
    points = np.asarray(points, dtype=float)
    centred = points - points.mean(axis=-2, keepdims=True)
    _, _, vt = np.linalg.svd(centred, full_matrices=False)
    return np.einsum('...nk,...jk->...nj', centred, vt[..., :2, :])


def convex_polygon(xy):
    """Corners of the convex hull of 2-D points, counter-clockwise (monotone chain).

    Parameters
    ----------
    xy : (n, 2) float

    Returns
    -------
    (k, 2) float: the corners; k < 3 when the points are (nearly) collinear or coincident.
    """
    xy = np.asarray(xy, dtype=float)
    if len(xy) == 0:
        return xy[:1]
    order = np.lexsort((xy[:, 1], xy[:, 0]))
    pts = [tuple(p) for p in xy[order]]
    # The diameter of the points is the diameter of their hull: a first hull without tolerance
    # (its corners are few, and the pairwise distances are taken in blocks) keeps time and memory
    # near-linear in the number of contacts.
    hull = np.array(_hull_chain(pts, 0.0))
    diameter2 = _diameter2(hull if len(hull) else xy[:1])
    if diameter2 == 0.0:
        return xy[:1]
    return np.array(_hull_chain(pts, COLLINEAR_TOL * diameter2))


def _hull_chain(pts, tol):
    """Monotone chain over points sorted by (x, y): corners counter-clockwise."""
    def chain(seq):
        out: list[Any] = []
        for p in seq:
            while len(out) >= 2:
                (ax, ay), (bx, by) = out[-2], out[-1]
                if (bx - ax) * (p[1] - ay) - (by - ay) * (p[0] - ax) > tol:
                    break
                out.pop()
            out.append(p)
        return out

    lower, upper = chain(pts), chain(reversed(pts))
    return lower[:-1] + upper[:-1]


def _diameter2(xy, block=1024):
    """Largest squared distance between two of the points, in blocks of rows (bounded memory)."""
    best = 0.0
    for start in range(0, len(xy), block):
        part = xy[start:start + block]
        best = max(best, float(np.max(np.sum((part[:, None] - xy[None]) ** 2, axis=-1))))
    return best


def polygon_area(corners):
    """Area of a simple polygon given counter-clockwise corners (shoelace).

    Parameters
    ----------
    corners : (k, 2) float, metres

    Returns
    -------
    float, m^2 (0 for k < 3)
    """
    if len(corners) < 3:
        return 0.0
    x, y = corners[:, 0], corners[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def interior_angles(corners):
    """Interior angles of a polygon, degrees.

    Parameters
    ----------
    corners : (..., k, 2 or 3) float, in order around the polygon

    Returns
    -------
    (..., k) float, degrees
    """
    corners = np.asarray(corners, dtype=float)
    prev = np.roll(corners, 1, axis=-2) - corners
    nxt = np.roll(corners, -1, axis=-2) - corners
    if corners.shape[-1] == 2:
        cross = np.abs(prev[..., 0] * nxt[..., 1] - prev[..., 1] * nxt[..., 0])
    else:
        cross = np.linalg.norm(np.cross(prev, nxt), axis=-1)
    return np.degrees(np.arctan2(cross, np.sum(prev * nxt, axis=-1)))


def shape_metric(angles):
    """QB3 = 1 - sum |theta_i - theta_mean| / theta_max over the k corners (Table 2.2 reading).

    theta_mean = 180 (k - 2) / k and theta_max = (k - 2)(180 - theta_mean) + 2 theta_mean, the sum
    of deviations of a polygon flattened into a line (two corners at 0, the rest at 180).

    Parameters
    ----------
    angles : (..., k) float, degrees, k >= 3

    Returns
    -------
    (...) float in [0, 1]: 1 for a regular polygon
    """
    k = angles.shape[-1]
    mean = 180.0 * (k - 2) / k
    worst = (k - 2) * (180.0 - mean) + 2.0 * mean
    return 1.0 - np.sum(np.abs(angles - mean), axis=-1) / worst


def polygon_metrics(points):
    """Area and QB3 of the contact polygon of one grasp.

    Parameters
    ----------
    points : (n, 3) float, metres, n >= 3

    Returns
    -------
    area : float, m^2
    qb3 : float
    """
    corners = convex_polygon(plane_coordinates(points))
    if len(corners) < 3:
        return 0.0, 0.0
    return polygon_area(corners), float(shape_metric(interior_angles(corners)))


def triangle_metrics(points):
    """Area and QB3 of a stack of three-contact grasps (no projection or hull needed).

    Parameters
    ----------
    points : (..., 3, 3) float, metres

    Returns
    -------
    area : (...) float, m^2
    qb3 : (...) float
    """
    points = np.asarray(points, dtype=float)
    edges = points - np.roll(points, 1, axis=-2)
    cross2 = np.linalg.norm(np.cross(edges[..., 1, :], edges[..., 2, :]), axis=-1)
    diameter2 = np.max(np.sum(edges ** 2, axis=-1), axis=-1)
    flat = cross2 <= COLLINEAR_TOL * diameter2
    qb3 = shape_metric(interior_angles(points))
    return np.where(flat, 0.0, 0.5 * cross2), np.where(flat, 0.0, qb3)
