"""Collision geometry made for simulation: bounded in size, built once and cached on disk.

A scanned mesh has tens of thousands of faces; pybullet's cost per closing grows with the faces
near the fingers, and its distance queries return one point per face within their horizon. Every
object therefore gets, keyed by its mesh hash and the :class:`CollisionSettings`:

* a **static mesh** for the closure on a fixed object (a concave triangle mesh): the mesh itself
  when it has at most ``max_faces`` faces (every built-in object), else the quadric decimation
  (fast-simplification, through trimesh) with the fewest faces whose two-sided deviation from the
  original is within ``tolerance``, at most ``max_faces``;
* **convex parts** for the free object of the executor: the existing decomposition
  (:func:`graspq_core.objects.cache.convex_parts`: the mesh when convex, the hull of each closed
  body, else V-HACD) of the static mesh, so a detailed mesh is decomposed at bounded cost.

Contacts found on either are projected onto the original mesh for the metrics
(:func:`graspq_core.closure.projection.project_contacts`). Files live in
``cache_dir()/collision/`` with a JSON note of what was built (faces, deviation, method, seconds).
docs/objects-and-candidates.md, "Collision geometry".
"""

import hashlib
import json
import time
from dataclasses import asdict, dataclass
from functools import cached_property
from typing import Any

import numpy as np
import trimesh

from graspq_core.caching import BoundedCache
from graspq_core.errors import InputError
from graspq_core.objects import cache

#: Bump when the way collision geometry is built changes (part of every cache key).
FORMAT = 1
#: Static meshes kept in memory by file path (for the palm-inside test of the closure).
_STATIC_MESHES = BoundedCache(8)


@dataclass(frozen=True)
class CollisionSettings:
    """How collision geometry is simplified (every field is part of the cache key).

    max_faces : int, meshes with at most this many faces are used as they are; larger ones are
        decimated to at most this many
    tolerance : float, m, the largest two-sided deviation the decimation may add (the search
        stops at the first face count within it)
    min_faces : int, the smallest face count tried
    """

    max_faces: int = 4000
    tolerance: float = 1e-3
    min_faces: int = 256

    def validate(self):
        """Raise :class:`InputError` on a bad value; return self."""
        if int(self.min_faces) < 4 or int(self.max_faces) < int(self.min_faces):
            raise InputError(f'collision faces must satisfy 4 <= min_faces <= max_faces, got '
                             f'{self.min_faces} and {self.max_faces}')
        if not (np.isfinite(self.tolerance) and self.tolerance > 0):
            raise InputError(f'collision tolerance must be a positive length in metres, got '
                             f'{self.tolerance}')
        return self

    def key(self):
        """A short digest of the settings and :data:`FORMAT`."""
        text = json.dumps({'format': FORMAT, **asdict(self)}, sort_keys=True)
        return hashlib.sha1(text.encode()).hexdigest()[:8]


DEFAULT_SETTINGS = CollisionSettings()


def deviation(mesh, simplified, samples=4000, seed=0):
    """Two-sided deviation between a mesh and its simplification, m.

    The larger of: the distance from points of ``mesh`` (vertices and face centroids, at most
    ``samples`` of each) to ``simplified``, and from the vertices and face centroids of
    ``simplified`` to ``mesh`` (a sampled Hausdorff distance).

    Returns
    -------
    float, m
    """
    from graspq_core.closure.projection import surface_index
    rng = np.random.default_rng(seed)

    def probe(m):
        pts = np.concatenate([m.vertices, m.triangles_center])
        if len(pts) > 2 * samples:
            pts = pts[rng.choice(len(pts), 2 * samples, replace=False)]
        return pts

    # trimesh's box queries suit the decimated mesh's long faces; the k-d index of the original
    # (small, even faces) is the one the projection uses anyway
    there = trimesh.proximity.closest_point(simplified, probe(mesh))[1]
    back = surface_index(mesh).closest(probe(simplified))[2]
    return float(max(there.max(), back.max()))


#: Quadric decimation aggressiveness: 3 keeps scanned shapes closed and within about 0.6 mm at
#: 2,000 faces, where fast-simplification's default (7) leaves 2 mm and open edges.
AGGRESSION = 3


def decimate(mesh, faces):
    """Quadric decimation of ``mesh`` to about ``faces`` faces (fast-simplification).

    Returns
    -------
    trimesh.Trimesh
    """
    try:
        out = mesh.simplify_quadric_decimation(face_count=int(faces), aggression=AGGRESSION)
    except ImportError:
        raise InputError('decimating a detailed mesh needs fast-simplification '
                         '(pip install -r requirements/core.txt)') from None
    out.remove_unreferenced_vertices()
    return out


def simplify(mesh, settings=DEFAULT_SETTINGS):
    """The static collision mesh of ``mesh`` and how it was obtained.

    Face counts ``min_faces``, twice that, ... up to ``max_faces`` are tried until one is within
    ``tolerance``; one bisection step then tries the count halfway back.

    Returns
    -------
    simplified : trimesh.Trimesh (``mesh`` itself when it is small enough)
    info : dict: faces, original_faces, deviation (m; 0 when exact), method ('exact' |
        'decimated'), tried (list of (faces, deviation))
    """
    settings.validate()
    n = len(mesh.faces)
    if n <= settings.max_faces:
        return mesh, {'method': 'exact', 'faces': n, 'original_faces': n, 'deviation': 0.0,
                      'tried': []}
    tried: list[tuple[int, Any]] = []
    best = None

    def attempt(target):
        candidate = decimate(mesh, target)
        if tried and tried[-1][0] == len(candidate.faces):   # the decimation stopped early
            return candidate, tried[-1][1]
        error = deviation(mesh, candidate)
        tried.append((len(candidate.faces), error))
        return candidate, error

    target, previous = int(settings.min_faces), None
    while True:
        target = min(target, int(settings.max_faces))
        best = attempt(target)
        if best[1] <= settings.tolerance or target >= settings.max_faces:
            break
        previous, target = target, target * 2
    if previous is not None and best[1] <= settings.tolerance:
        middle = attempt((previous + target) // 2)
        if middle[1] <= settings.tolerance:
            best = middle
    simplified, error = best
    return simplified, {'method': 'decimated', 'faces': len(simplified.faces),
                        'original_faces': n, 'deviation': error, 'tried': tried}


@dataclass(frozen=True)
class CollisionGeometry:
    """The cached collision files of one mesh.

    static_path : str, OBJ of the static mesh (one group), for ``GEOM_FORCE_CONCAVE_TRIMESH``
    parts_path : str or None, OBJ with one group per convex part, for a free (dynamic) body;
        None when the static mesh is exact: then the mesh's own parts
        (:func:`graspq_core.objects.cache.convex_parts_file`) are made on first use, as always
    info : dict, what was built: ``static`` (see :func:`simplify`), ``parts`` (method, count),
        ``seconds``
    """

    static_path: str
    parts_path: str
    info: dict

    @property
    def exact(self):
        """True when the static mesh is the original mesh (no projection needed)."""
        return self.info['static']['method'] == 'exact'

    @property
    def deviation(self):
        """float, m, the static mesh's deviation from the original."""
        return float(self.info['static']['deviation'])

    @property
    def parts_exact(self):
        """True when the convex parts are the mesh itself (a convex single body)."""
        return self.exact and self.info['parts']['method'] == 'convex'

    @cached_property
    def static_mesh(self):
        """trimesh.Trimesh, the static mesh as loaded from its file (kept per process)."""
        return _STATIC_MESHES.get(self.static_path, lambda: trimesh.load(
            self.static_path, force='mesh', process=True))


def collision_geometry(mesh, settings=None):
    """The :class:`CollisionGeometry` of a mesh, built on first use and cached on disk.

    Parameters
    ----------
    mesh : trimesh.Trimesh, metres, watertight
    settings : CollisionSettings or None (the defaults)

    Returns
    -------
    CollisionGeometry
    """
    settings = (settings or DEFAULT_SETTINGS).validate()
    folder = cache.cache_dir() / 'collision'
    folder.mkdir(exist_ok=True)
    stem = folder / f'{cache.mesh_key(mesh)}_{settings.key()}'
    note = stem.with_suffix('.json')
    static = f'{stem}_static.obj'
    parts: str | None = f'{stem}_parts.obj'
    if note.exists():
        try:
            info = json.loads(note.read_text())
            return CollisionGeometry(info['static_path'], info['parts_path'], info)
        except (OSError, ValueError, KeyError):
            pass  # a damaged note is rebuilt
    start = time.perf_counter()
    simplified, static_info = simplify(mesh, settings)
    if static_info['method'] == 'exact':
        static = cache.mesh_file(mesh)          # the file the closure always loaded
        parts = None                            # the executor's parts as before, on first use
        parts_method, n_parts = _parts_method(mesh), None
    else:
        cache._write_atomic(static, cache.obj_text([simplified]))
        pieces, parts_method = cache.convex_parts(simplified)
        cache._write_atomic(parts, cache.obj_text(pieces))
        n_parts = len(pieces)
    info = {'static': static_info, 'parts': {'method': parts_method, 'count': n_parts},
            'settings': asdict(settings), 'static_path': str(static),
            'parts_path': None if parts is None else str(parts),
            'seconds': round(time.perf_counter() - start, 3)}
    text = json.dumps(info, indent=1)
    cache._write_atomic(note, text)
    info = json.loads(text)      # the same value whether built now or read back
    return CollisionGeometry(str(static), info['parts_path'], info)


def _parts_method(mesh):
    if mesh.body_count == 1 and mesh.is_convex:
        return 'convex'
    return 'bodies' if mesh.body_count > 1 else 'vhacd'

