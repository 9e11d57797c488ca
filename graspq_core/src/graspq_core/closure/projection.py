"""Closest points on a triangle mesh, and contacts projected onto an object's original surface.

The closure and the executor find contacts on simplified collision geometry
(:mod:`graspq_core.objects.collision`); the metrics take their points and normals from the real
mesh: :func:`project_contacts` moves each contact to the closest point of the original surface
whose face looks the same way as the contact (so a contact on one side of a thin wall does not
jump to the other side) and gives it that face's normal. docs/hands.md, "Collision geometry".

:class:`SurfaceIndex` answers closest-point queries in time that does not grow with the number
of faces (a k-d tree of face centroids per size class of faces, exact point-triangle distances on
the few faces near the query); building one costs about 50 ms per 100,000 faces.
"""

import numpy as np
from scipy.spatial import cKDTree

from graspq_core.caching import BoundedCache
from graspq_core.types import Contact

#: Indices of the original meshes, by mesh key (a process closes on a handful of objects).
_INDICES = BoundedCache(8)


def closest_on_triangles(points, a, b, c):
    """Closest point of each triangle to each point (Ericson, Real-Time Collision Detection 5.1.5).

    Parameters
    ----------
    points, a, b, c : (n, 3) float, m: query points and the triangles' corners, row by row

    Returns
    -------
    (n, 3) float, m, the closest point of triangle i to point i
    """
    p = np.asarray(points, float)
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = np.einsum('ij,ij->i', ab, ap), np.einsum('ij,ij->i', ac, ap)
    bp = p - b
    d3, d4 = np.einsum('ij,ij->i', ab, bp), np.einsum('ij,ij->i', ac, bp)
    cp = p - c
    d5, d6 = np.einsum('ij,ij->i', ab, cp), np.einsum('ij,ij->i', ac, cp)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    with np.errstate(divide='ignore', invalid='ignore'):
        denom = va + vb + vc
        v = np.where(denom != 0, vb / denom, 0.0)
        w = np.where(denom != 0, vc / denom, 0.0)
        out = a + ab * v[:, None] + ac * w[:, None]
        # edge and vertex regions, lowest priority first (a later mask overrides an earlier one)
        bc = (va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0)
        t = np.where(bc, (d4 - d3) / ((d4 - d3) + (d5 - d6)), 0.0)
        out[bc] = (b + (c - b) * np.nan_to_num(t)[:, None])[bc]
        on_ac = (vb <= 0) & (d2 >= 0) & (d6 <= 0)
        t = np.where(on_ac, d2 / (d2 - d6), 0.0)
        out[on_ac] = (a + ac * np.nan_to_num(t)[:, None])[on_ac]
        at_c = (d6 >= 0) & (d5 <= d6)
        out[at_c] = c[at_c]
        on_ab = (vc <= 0) & (d1 >= 0) & (d3 <= 0)
        t = np.where(on_ab, d1 / (d1 - d3), 0.0)
        out[on_ab] = (a + ab * np.nan_to_num(t)[:, None])[on_ab]
    at_b = (d3 >= 0) & (d4 <= d3)
    out[at_b] = b[at_b]
    at_a = (d1 <= 0) & (d2 <= 0)
    out[at_a] = a[at_a]
    return out


class SurfaceIndex:
    """Closest-point queries on one triangle mesh.

    Faces are sorted into size classes (by the distance from their centroid to their farthest
    corner, in factors of two) with a k-d tree of centroids each, so a query looks at the faces
    near the point and not at every large face of a mixed mesh.

    Parameters
    ----------
    vertices : (v, 3) float, m
    faces : (f, 3) int
    """

    def __init__(self, vertices, faces):
        vertices = np.asarray(vertices, float)
        faces = np.asarray(faces, dtype=np.int64)
        self.triangles = vertices[faces]                                   # (f, 3, 3)
        cross = np.cross(self.triangles[:, 1] - self.triangles[:, 0],
                         self.triangles[:, 2] - self.triangles[:, 0])
        norm = np.linalg.norm(cross, axis=1, keepdims=True)
        #: (f, 3) float, unit outward face normals (zero for degenerate faces)
        self.normals = np.divide(cross, norm, out=np.zeros_like(cross), where=norm > 0)
        centroids = self.triangles.mean(axis=1)
        radii = np.linalg.norm(self.triangles - centroids[:, None, :], axis=2).max(axis=1)
        level = np.floor(np.log2(np.maximum(radii, 1e-9) / max(radii.min(), 1e-9))).astype(int)
        self._levels = []
        for k in np.unique(level):
            members = np.flatnonzero(level == k)
            self._levels.append((members, cKDTree(centroids[members]),
                                 float(radii[members].max())))

    @property
    def n_faces(self):
        return len(self.triangles)

    def closest(self, points, facing=None, reach=0.0):
        """Closest surface points.

        Parameters
        ----------
        points : (n, 3) float, m
        facing : (n, 3) float or None, outward directions: when given, only faces whose normal
            has a positive component along it count (the closest of all faces when none does)
        reach : float, m, faces closer than this are considered even when a nearer face exists
            (with ``facing``, the distance at which a face of the right side is still found)

        Returns
        -------
        points : (n, 3) float, m, on the surface
        faces : (n,) int, the face each point lies on
        distances : (n,) float, m, from the query point
        """
        points = np.atleast_2d(np.asarray(points, float))
        n = len(points)
        bound = np.full(n, np.inf)
        for _, tree, _ in self._levels:           # a centroid is a point of the surface
            bound = np.minimum(bound, tree.query(points)[0])
        radius = np.maximum(bound, float(reach))
        out_points, out_faces = np.zeros((n, 3)), np.zeros(n, dtype=np.int64)
        for start in range(0, n, 2048):                 # bounded memory for large batches
            stop = min(n, start + 2048)
            out_points[start:stop], out_faces[start:stop] = self._closest_chunk(
                points[start:stop], radius[start:stop],
                None if facing is None else np.asarray(facing, float)[start:stop])
        return out_points, out_faces, np.linalg.norm(out_points - points, axis=1)

    def _closest_chunk(self, points, radius, facing):
        row_parts, col_parts = [], []
        for members, tree, rmax in self._levels:
            lists = tree.query_ball_point(points, radius + rmax)
            counts = np.fromiter((len(x) for x in lists), dtype=np.int64, count=len(lists))
            if counts.sum() == 0:
                continue
            row_parts.append(np.repeat(np.arange(len(points)), counts))
            col_parts.append(
                members[np.concatenate([np.asarray(x, dtype=np.int64) for x in lists])])
        rows, cols = np.concatenate(row_parts), np.concatenate(col_parts)
        tri = self.triangles[cols]
        q = closest_on_triangles(points[rows], tri[:, 0], tri[:, 1], tri[:, 2])
        d = np.linalg.norm(q - points[rows], axis=1)
        if facing is not None:
            # faces looking the wrong way only count for points that have no right-facing face
            wrong = np.einsum('ij,ij->i', self.normals[cols], facing[rows]) <= 0
            has_right = np.zeros(len(points), dtype=bool)
            has_right[rows[~wrong]] = True
            d = np.where(wrong & has_right[rows], np.inf, d)
        order = np.lexsort((d, rows))                    # by point, nearest first
        first = order[np.r_[True, rows[order][1:] != rows[order][:-1]]]
        return q[first], cols[first]


def surface_index(mesh):
    """The :class:`SurfaceIndex` of a trimesh mesh (kept per process by mesh key)."""
    from graspq_core.objects.cache import mesh_key
    return _INDICES.get(mesh_key(mesh), lambda: SurfaceIndex(mesh.vertices, mesh.faces))


def project_contacts(mesh, contacts, reach=0.0):
    """Contacts moved onto a mesh: closest point on a face looking the contact's way, its normal.

    Parameters
    ----------
    mesh : trimesh.Trimesh, the object's original mesh, in the contacts' frame
    contacts : list of types.Contact (normals into the object)
    reach : float, m, how far from a contact a face of the right side is still searched (the
        collision geometry's deviation plus the contact distance)

    Returns
    -------
    list of types.Contact: the same links, joints and forces; points on ``mesh``; normals the
    faces' inward normals
    """
    if not contacts:
        return []
    index = surface_index(mesh)
    outward = -np.array([c.normal for c in contacts], dtype=float)
    points, faces, _ = index.closest([c.point for c in contacts], facing=outward, reach=reach)
    return [Contact(point=p, normal=-index.normals[f], link=c.link, joints=c.joints,
                    force=c.force)
            for c, p, f in zip(contacts, points, faces)]


def on_original_surface(obj, contacts, contact_distance=0.0, parts=False):
    """Contacts read on an object's collision geometry, moved onto its original mesh.

    A no-op when that geometry is the mesh itself (``obj.collision.exact``, or
    ``parts_exact`` for the executor's convex parts) or when ``obj`` has no collision geometry.

    Parameters
    ----------
    obj : ObjectModel, contacts in its frame
    contacts : list of types.Contact
    contact_distance : float, m, the largest separation read as a contact
    parts : bool, the contacts come from the convex parts (free object), not the static mesh

    Returns
    -------
    list of types.Contact
    """
    geometry = getattr(obj, 'collision', None)
    if not contacts or geometry is None or (geometry.parts_exact if parts else geometry.exact):
        return contacts
    # the parts of a decimated mesh deviate from it by about the decomposition's concavity;
    # a generous reach keeps a contact on its own side of the surface
    reach = geometry.deviation + contact_distance + (0.005 if parts else 0.0)
    return project_contacts(obj.mesh, contacts, reach)
