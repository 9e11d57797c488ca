"""The object model: a closed mesh in metres with its physical properties."""

from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
import trimesh
from scipy.spatial.transform import Rotation

from graspq_core.caching import BoundedCache
from graspq_core.errors import InputError
from graspq_core.objects import cache

#: Largest bounding-box side (m) above which an object is 'large' (lifted 25 cm by the executor)
#: and below which it is 'small'.
LARGE_SIZE = 0.25
SMALL_SIZE = 0.08

#: Stable poses by mesh geometry (the light and heavy variants share theirs).
_STABLE_POSES = BoundedCache(256)


def size_class(extents):
    """'small' (largest side < 8 cm), 'large' (> 25 cm) or 'medium'."""
    largest = float(np.max(extents))
    if largest > LARGE_SIZE:
        return 'large'
    if largest < SMALL_SIZE:
        return 'small'
    return 'medium'


@dataclass(eq=False)
class ObjectModel:
    """A graspable object in its own frame (see ``docs/objects-and-candidates.md``).

    Build one with :func:`graspq_core.objects.load_object` or :func:`make_object`, which fill the
    derived properties; all values are SI and in the object frame.

    Attributes
    ----------
    id, variant : str
    mesh : trimesh.Trimesh, metres, watertight (possibly several closed bodies)
    mass : float, kg
    center_of_mass : (3,) float, m
    inertia : (3, 3) float, kg m^2, about the centre of mass, object-frame axes
    volume : float, m^3
    bounds : (2, 3) float, m, axis-aligned bounding box
    center : (3,) float, m, bounding-box centre (the metrics' reference point)
    distance_max : float, m, bounding-box centre to a corner
    size_class : {'small', 'medium', 'large'}
    source : str, where the mesh came from
    description : str
    repairs : list of str, repairs applied when loading
    collision_settings : objects.collision.CollisionSettings or None (the defaults), how
        :attr:`collision` simplifies the mesh; set it before the first use
    """

    id: str
    variant: str
    mesh: trimesh.Trimesh
    mass: float
    center_of_mass: np.ndarray
    inertia: np.ndarray
    volume: float
    bounds: np.ndarray
    center: np.ndarray
    distance_max: float
    size_class: str
    source: str = ''
    description: str = ''
    repairs: list = field(default_factory=list)
    collision_settings: object = None

    @property
    def extents(self):
        """(3,) float, m, bounding-box side lengths."""
        return self.bounds[1] - self.bounds[0]

    @property
    def density(self):
        """float, kg/m^3, mean density."""
        return self.mass / self.volume

    @property
    def principal_inertia(self):
        """Principal moments (3,) kg m^2 and the (4,) quaternion of the principal axes in the
        object frame (columns of its rotation are the axes), e.g. for pybullet's
        ``localInertiaDiagonal`` and ``baseInertialFrameOrientation``."""
        moments, axes = np.linalg.eigh(self.inertia)
        if np.linalg.det(axes) < 0:
            axes[:, 2] *= -1
        return moments, Rotation.from_matrix(axes).as_quat()

    @cached_property
    def collision_path(self):
        """str, a cached OBJ file of the mesh (one group) for pybullet ``GEOM_MESH``; use
        ``flags=GEOM_FORCE_CONCAVE_TRIMESH`` for the exact concave shape of a fixed body."""
        return cache.mesh_file(self.mesh)

    @cached_property
    def convex_parts_path(self):
        """str, a cached OBJ file with one group per convex part, for dynamic (free) bodies.

        The parts of :attr:`collision` (the decomposition of a detailed mesh's simplified
        static mesh). The first call on a concave single-body mesh runs V-HACD (seconds); later
        calls, in any process, reuse the cached file."""
        return self.collision.parts_path or cache.convex_parts_file(self.mesh)

    @cached_property
    def collision(self):
        """:class:`~graspq_core.objects.collision.CollisionGeometry`: the bounded collision
        geometry of the mesh (the static closure's mesh, the executor's convex parts), built on
        first use and cached on disk by mesh hash and settings."""
        from graspq_core.objects.collision import collision_geometry
        return collision_geometry(self.mesh, self.collision_settings)

    @property
    def static_collision_path(self):
        """str, the OBJ the static closure loads (``GEOM_FORCE_CONCAVE_TRIMESH``): the mesh
        itself up to :attr:`CollisionSettings.max_faces` faces, else its decimation."""
        return self.collision.static_path

    def stable_poses(self, k=None, min_angle=0.0):
        """Resting poses on a horizontal table, most probable first.

        Parameters
        ----------
        k : int or None, how many to return (all when None)
        min_angle : float, rad; a pose whose up direction (world +z seen in the object frame, i.e.
            minus the gravity vector) is within ``min_angle`` of a more probable kept pose is
            merged into it (its probability added). Faceted round objects have one pose per
            facet; a few tenths of a radian keep only distinct gravity vectors.

        Returns
        -------
        list of ((4, 4) float, float): transform world <- object that puts the object on the
        plane z = 0 (the mesh's lowest vertex) with its centre of mass above the world origin,
        and the probability of landing in that pose (quasi-static, from trimesh's
        ``compute_stable_poses`` on the hull of :meth:`resting_geometry`: a detailed mesh's
        from its bounded collision geometry).
        """
        kept: list[Any] = []
        ups: list[Any] = []
        for matrix, probability in self._stable_poses:
            up = matrix[2, :3]
            near = [i for i, other in enumerate(ups) if np.dot(up, other) > np.cos(min_angle)]
            if min_angle > 0 and near:
                kept[near[0]] = (kept[near[0]][0], kept[near[0]][1] + probability)
                continue
            kept.append((matrix.copy(), probability))
            ups.append(up)
        return kept if k is None else kept[:int(k)]

    @cached_property
    def _stable_poses(self):
        # Keyed by geometry: the light and heavy variants (uniform density) share their poses.
        key = cache.mesh_key(self.mesh)
        if len(self.mesh.faces) > self._collision_settings.max_faces:
            key += f':{self._collision_settings.key()}'   # may come from the collision mesh
        return _STABLE_POSES.get(key, self._compute_stable_poses)

    @property
    def _collision_settings(self):
        from graspq_core.objects.collision import DEFAULT_SETTINGS
        return self.collision_settings or DEFAULT_SETTINGS

    def resting_geometry(self):
        """(mesh, what): the mesh whose convex hull the stable poses are computed on.

        trimesh's ``compute_stable_poses`` builds a topple graph over every face of the convex
        hull, which costs seconds per thousand faces (32 of 39 s of ``graspq generate`` on an
        80k-face convex mesh). So: the mesh itself when it has at most the collision settings'
        ``max_faces`` faces (every built-in object: unchanged); else its convex hull when that
        has at most ``max_faces`` faces (the same poses, e.g. a concave scan); else the convex
        hull of the bounded static collision mesh (:attr:`collision`, within its ``tolerance``
        of the mesh), as long as the centre of mass lies inside it (else the full hull).
        ``what`` is 'mesh', 'hull' or 'collision'.
        """
        limit = int(self._collision_settings.max_faces)
        if len(self.mesh.faces) <= limit:
            return self.mesh, 'mesh'
        hull = self.mesh.convex_hull
        if len(hull.faces) <= limit:
            return hull, 'hull'
        static = self.collision.static_mesh.convex_hull
        inside = np.all(np.einsum('ij,ij->i', self.center_of_mass - static.triangles_center,
                                  static.face_normals) < 0)
        return (static, 'collision') if inside else (hull, 'hull')

    def _compute_stable_poses(self):
        mesh, _ = self.resting_geometry()
        transforms, probabilities = trimesh.poses.compute_stable_poses(
            mesh, center_mass=self.center_of_mass, sigma=0.0, n_samples=1)
        poses = []
        for matrix, probability in zip(transforms, probabilities):
            matrix = np.array(matrix, dtype=float)
            lowest = (self.mesh.vertices @ matrix[:3, :3].T)[:, 2].min()
            com = matrix[:3, :3] @ self.center_of_mass
            matrix[:3, 3] = [-com[0], -com[1], -lowest]
            poses.append((matrix, float(probability)))
        return poses

    def summary(self):
        """A JSON-ready dict of the properties (no mesh)."""
        return {
            'id': self.id, 'variant': self.variant, 'mass': self.mass,
            'volume': self.volume, 'density': self.density,
            'center_of_mass': self.center_of_mass.tolist(), 'inertia': self.inertia.tolist(),
            'bounds': self.bounds.tolist(), 'extents': self.extents.tolist(),
            'center': self.center.tolist(), 'distance_max': self.distance_max,
            'size_class': self.size_class, 'n_vertices': len(self.mesh.vertices),
            'n_faces': len(self.mesh.faces), 'n_bodies': int(self.mesh.body_count),
            'source': self.source, 'description': self.description, 'repairs': list(self.repairs),
        }


def make_object(mesh, mass=None, density=None, id='object', variant='custom', source='',
                description='', repairs=()):
    """Compute the physical properties of a closed mesh and wrap them in an :class:`ObjectModel`.

    Parameters
    ----------
    mesh : trimesh.Trimesh, metres, watertight
    mass : float, kg, or None
    density : float, kg/m^3, or None; exactly one of ``mass`` and ``density`` is given
    id, variant, source, description : str
    repairs : sequence of str

    Returns
    -------
    ObjectModel
    """
    if (mass is None) == (density is None):
        raise InputError('give exactly one of mass (kg) or density (kg/m^3)')
    volume = float(mesh.volume)
    if not volume > 0:
        raise InputError(f'{id}: mesh does not enclose a positive volume')
    value = mass if mass is not None else density
    if not np.isfinite(value) or value <= 0:
        what = 'mass' if mass is not None else 'density'
        raise InputError(f'{what} must be a positive number, got {value}')
    mass = float(mass if mass is not None else density * volume)
    bounds = np.array(mesh.bounds, dtype=float)
    extents = bounds[1] - bounds[0]
    # trimesh's inertia is about the centre of mass at unit density: scale by the mean density.
    inertia = np.array(mesh.moment_inertia, dtype=float) * (mass / volume)
    return ObjectModel(
        id=id, variant=variant, mesh=mesh, mass=mass,
        center_of_mass=np.array(mesh.center_mass, dtype=float), inertia=inertia, volume=volume,
        bounds=bounds, center=bounds.mean(axis=0), distance_max=float(np.linalg.norm(extents) / 2),
        size_class=size_class(extents), source=source, description=description,
        repairs=list(repairs))
