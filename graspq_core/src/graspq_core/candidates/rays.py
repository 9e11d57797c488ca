"""Ray queries on object meshes, safe across threads: the bounding-box rays of the thesis's
generator and the first hits of rays on a mesh's outer surface."""

import threading

import numpy as np

# trimesh's ray queries are not thread-safe: the triangle R-tree (libspatialindex through ctypes,
# which releases the GIL) and the mesh's cache are shared by every thread that casts rays on one
# mesh, and concurrent queries corrupt them for good (other hits, later segfaults). Every use of a
# mesh's ray and sampling machinery in this module holds this lock; generation is a few tens of ms,
# so serialising it costs little next to the closures.
MESH_LOCK = threading.RLock()


class LockedRays:
    """A mesh's ray intersector whose every query holds :data:`MESH_LOCK` (``mesh.contains``,
    ``mesh.ray.intersects_*``), for meshes shared by threads; see :func:`thread_safe_rays`."""

    def __init__(self, inner):
        self._inner = inner

    def __reduce__(self):  # meshes travel to worker processes: the proxy goes with them
        return (LockedRays, (self._inner,))

    def __getattr__(self, name):
        if name == '_inner' or name.startswith('__'):
            raise AttributeError(name)
        attr = getattr(self._inner, name)
        if not callable(attr):
            return attr

        def locked(*args, **kwargs):
            with MESH_LOCK:
                return attr(*args, **kwargs)
        return locked


def thread_safe_rays(mesh):
    """Make ``mesh.ray`` (and so ``mesh.contains``) safe to call from several threads; returns
    the mesh. Idempotent."""
    ray = getattr(mesh, 'ray', None)
    if ray is not None and not isinstance(ray, LockedRays):
        mesh.ray = LockedRays(ray)
    return mesh


def grid_offsets(half, delta):
    """Offsets ``k * delta`` from a face centre that stay strictly inside the face.

    Parameters
    ----------
    half : float, m, half the face side
    delta : float, m

    Returns
    -------
    (2 k + 1,) float, m, with ``k = ceil(half / delta) - 1``: points on the box edges are left out,
    because a ray along an edge grazes the neighbouring face.
    """
    k = max(int(np.ceil(half / delta - 1e-9)) - 1, 0)
    return np.arange(-k, k + 1) * delta


def box_rays(bounds, delta, margin=0.01):
    """Approach rays on a grid over the six faces of a box, pointing inwards.

    Parameters
    ----------
    bounds : (2, 3) float, m
    delta : float, m, grid spacing
    margin : float, m, origins are moved this far outwards from the faces

    Returns
    -------
    origins : (n, 3) float, m
    directions : (n, 3) float, unit, the inward face normals
    """
    bounds = np.asarray(bounds, dtype=float)
    center, half = bounds.mean(axis=0), (bounds[1] - bounds[0]) / 2
    origins, directions = [], []
    for axis in range(3):
        u, v = [a for a in range(3) if a != axis]
        du, dv = np.meshgrid(grid_offsets(half[u], delta), grid_offsets(half[v], delta),
                             indexing='ij')
        for sign in (1.0, -1.0):
            points = np.tile(center, (du.size, 1))
            points[:, u] += du.ravel()
            points[:, v] += dv.ravel()
            points[:, axis] += sign * (half[axis] + margin)
            inward = np.zeros(3)
            inward[axis] = -sign
            origins.append(points)
            directions.append(np.tile(inward, (du.size, 1)))
    return np.concatenate(origins), np.concatenate(directions)


def cast_rays(mesh, origins, directions):
    """First intersection of each ray with the mesh's outer surface.

    Parameters
    ----------
    mesh : trimesh.Trimesh
    origins, directions : (n, 3) float

    Returns
    -------
    index : (m,) int, the rays that hit, ascending
    points : (m, 3) float, m, first hit points
    normals : (m, 3) float, unit, outward face normals there
    """
    with MESH_LOCK:
        locations, index_ray, index_tri = mesh.ray.intersects_location(
            origins, directions, multiple_hits=True)
        face_normals = np.array(mesh.face_normals, dtype=float)
    if len(index_ray) == 0:
        return np.zeros(0, int), np.zeros((0, 3)), np.zeros((0, 3))
    distance = np.einsum('ij,ij->i', locations - origins[index_ray], directions[index_ray])
    # Sort by ray, then distance, and keep the first hit of each ray.
    order = np.lexsort((distance, index_ray))
    first = order[np.r_[True, np.diff(index_ray[order]) != 0]]
    normals = face_normals[index_tri[first]]
    # A hit on a face seen from behind means the ray started inside a part: not an outer surface.
    front = np.einsum('ij,ij->i', normals, directions[index_ray[first]]) < 0
    first = first[front]
    return index_ray[first], locations[first], face_normals[index_tri[first]]


def exit_distance(points, directions, bounds):
    """(n,) float, m: from points (n, 3) inside a box (bounds (2, 3)) to where rays along
    ``directions`` (n, 3) leave it (the slab method)."""
    with np.errstate(divide='ignore', invalid='ignore'):
        t = np.where(directions > 0, (bounds[1] - points) / directions,
                     np.where(directions < 0, (bounds[0] - points) / directions, np.inf))
    return t.min(axis=1)
