"""Grasp candidates: approach rays (thesis section 3.4, Table 4.2) and plain random sampling.

A candidate is a hand base pose in the object frame plus a preshape. With ``method='rays'`` a grid
of spacing ``delta`` on the six faces of the object's bounding box is cast inwards, perpendicular
to each face, onto the mesh (first hit); from every surface point ``n_directions`` approach
directions are taken within ``alpha_max`` of the inward surface normal (the first one along the
normal itself), and each is combined with every standoff, roll and preshape. The full product is
then subsampled uniformly to ``max_candidates``. With ``method='random'`` every candidate draws its
own surface point, direction in the cone, roll and preshape.

The hand is duck-typed: anything with ``name``, ``preshapes`` (list of dicts joint -> value) and
``palm_offset`` (m, hand base origin to palm surface along +z) will do.
"""

import hashlib
import json
import threading
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.spatial.transform import Rotation

from graspq_core import geometry
from graspq_core.errors import InputError
from graspq_core.types import Pose

if TYPE_CHECKING:
    from graspq_core.objects.model import ObjectModel

METHODS = ('rays', 'random')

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


@dataclass
class CandidateParams:
    """Parameters of candidate generation; the defaults are the thesis's Table 4.2.

    Attributes
    ----------
    delta : float, m, grid spacing on the bounding-box faces
    alpha_max : float, rad, largest angle between approach direction and inward surface normal
    standoffs : tuple of float, m, palm surface to surface point along the approach ray (theta)
    rolls : tuple of float, rad, hand rotations about the approach axis (N_r); Table 4.2 lists
        both 0 and 2 pi, which are the same pose and are kept as the thesis did
    max_candidates : int or None, cap; a larger set is subsampled uniformly without replacement
    method : {'rays', 'random'}
    n_directions : int, approach directions per surface point for 'rays' (1 when alpha_max == 0)
    margin : float, m, ray origins lie this far outside the bounding box
    up : (3,) float or None, the support's upward normal in the object frame (the object rests
        on a table); when given, approach directions rising more than ``max_rise`` (their
        component along ``up``) are not generated: no hand comes from under the table
    max_rise : float in [-1, 1], the largest upward component of a unit approach direction
        with ``up`` (0.2: up to ~11.5 degrees above horizontal)
    """

    delta: float = 0.01
    alpha_max: float = np.pi / 3
    standoffs: tuple = (0.01, 0.02)
    rolls: tuple = (0.0, np.pi / 2, np.pi, 3 * np.pi / 2, 2 * np.pi)
    max_candidates: int = 1000
    method: str = 'rays'
    n_directions: int = 8
    margin: float = 0.01
    up: tuple | None = None
    max_rise: float = 0.2

    def validate(self):
        """Raise :class:`InputError` on an out-of-range parameter; return self."""
        if not (np.isfinite(self.delta) and self.delta > 0):
            raise InputError(f'delta must be a positive length in metres, got {self.delta}')
        if not 0 <= self.alpha_max <= np.pi / 2:
            raise InputError(f'alpha_max must be in [0, pi/2] rad, got {self.alpha_max}')
        if len(self.standoffs) == 0 or min(self.standoffs) < 0:
            raise InputError('standoffs must be a non-empty list of non-negative distances')
        if len(self.rolls) == 0:
            raise InputError('rolls must be a non-empty list of angles')
        if self.max_candidates is not None and int(self.max_candidates) < 1:
            raise InputError(f'max_candidates must be at least 1, got {self.max_candidates}')
        if self.method not in METHODS:
            raise InputError(f'unknown candidate method {self.method!r} (known: rays, random)')
        if int(self.n_directions) < 1:
            raise InputError(f'n_directions must be at least 1, got {self.n_directions}')
        if self.up is not None:
            up = np.asarray(self.up, dtype=float)
            if up.shape != (3,) or not np.all(np.isfinite(up)) or np.linalg.norm(up) < 1e-9:
                raise InputError(f'up must be a non-zero 3-vector, got {self.up!r}')
            self.up = tuple(float(v) for v in up / np.linalg.norm(up))
        if not -1.0 <= float(self.max_rise) <= 1.0:
            raise InputError(f'max_rise must be in [-1, 1], got {self.max_rise}')
        return self


@dataclass
class Candidate:
    """One grasp hypothesis (see ``docs/contracts.md``).

    pose : hand base frame in the object frame (``frame_id='object'``), +z = approach direction
    approach : dict with ray_origin (3,), surface_point (3,), surface_normal (3,) (outward),
        direction (3,), alpha, standoff, roll
    """

    id: str
    object_id: str
    hand: str
    pose: Pose
    preshape: dict
    preshape_index: int
    approach: dict = field(default_factory=dict)

    def as_row(self):
        """The candidate's columns of ``candidates.csv`` (ids, pose, preshape, approach)."""
        row: dict[str, Any] = {'candidate_id': self.id, 'object_id': self.object_id,
                               'hand': self.hand}
        row.update(zip(('pose_x', 'pose_y', 'pose_z'), map(float, self.pose.position)))
        row.update(zip(('pose_qx', 'pose_qy', 'pose_qz', 'pose_qw'),
                       map(float, self.pose.quaternion)))
        row['preshape_index'] = self.preshape_index
        row.update({key: self.approach[key] for key in ('alpha', 'standoff', 'roll')})
        return row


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


def hand_poses(points, directions, standoffs, rolls, palm_offset):
    """Hand base poses for approach rays through surface points.

    Parameters
    ----------
    points : (n, 3) float, m, surface points
    directions : (n, 3) float, unit, approach directions (towards the object)
    standoffs : (n,) float, m, palm surface to surface point along the ray
    rolls : (n,) float, rad, about the approach axis
    palm_offset : float, m, hand base origin to palm surface along +z

    Returns
    -------
    positions : (n, 3) float, m
    rotations : (n, 3, 3) float, +z column = direction
    """
    directions = geometry.unit(directions)
    positions = points - (np.asarray(standoffs)[:, None] + palm_offset) * directions
    return positions, geometry.frames_from_z(directions, rolls)


def _id_prefix(obj, hand, params, seed):
    fields = asdict(params)
    if fields['up'] is None:   # the ids of unrestricted candidates stay what they always were
        del fields['up'], fields['max_rise']
    key = json.dumps({'object': obj.id, 'hand': hand.name, 'seed': seed,
                      'params': {k: (list(v) if isinstance(v, tuple) else v)
                                 for k, v in fields.items()}},
                     sort_keys=True, default=float)
    return hashlib.sha1(key.encode()).hexdigest()[:8]


def _preshapes(hand):
    preshapes = list(getattr(hand, 'preshapes', None) or [{}])
    return [dict(p) for p in preshapes]


def _exit_distance(points, directions, bounds):
    # Slab method: distance from points inside a box to where their rays leave it.
    with np.errstate(divide='ignore', invalid='ignore'):
        t = np.where(directions > 0, (bounds[1] - points) / directions,
                     np.where(directions < 0, (bounds[0] - points) / directions, np.inf))
    return t.min(axis=1)


def _outer_surface(mesh, points, normals, margin):
    # Sampled points on faces hidden inside a compound mesh (touching or overlapping parts) are
    # not graspable: keep a point only if a ray from outside along its normal hits it first. The
    # check rays start just outside the bounding box: short rays keep the ray search cheap.
    reach = _exit_distance(points, normals, mesh.bounds) + margin
    index, hits, _ = cast_rays(mesh, points + normals * reach[:, None], -normals)
    ok = np.zeros(len(points), dtype=bool)
    ok[index] = np.linalg.norm(hits - points[index], axis=1) < 1e-6
    return ok


def _ray_samples(obj, params, n_preshapes, rng):
    origins, inward = box_rays(obj.bounds, params.delta, params.margin)
    index, points, normals = cast_rays(obj.mesh, origins, inward)
    n_dir = 1 if params.alpha_max == 0 else int(params.n_directions)
    n_pts = len(points)
    axes = np.repeat(-normals, n_dir, axis=0)
    dirs, alphas, azimuths = geometry.sample_cone(axes, params.alpha_max, rng)
    # The first direction of every point is the normal itself (the thesis's alpha = 0 case).
    first = np.arange(n_pts) * n_dir
    dirs[first], alphas[first], azimuths[first] = axes[first], 0.0, 0.0
    rays = np.arange(n_pts * n_dir)
    if params.up is not None:   # only rays a hand can follow above the support
        rays = rays[dirs @ np.asarray(params.up) <= float(params.max_rise)]
    shape = (len(rays), len(params.standoffs), len(params.rolls), n_preshapes)
    total = int(np.prod(shape))
    if total == 0:
        return None
    if params.max_candidates is not None and total > params.max_candidates:
        flat = np.sort(rng.choice(total, size=int(params.max_candidates), replace=False))
    else:
        flat = np.arange(total)
    i_vray, i_st, i_roll, i_pre = np.unravel_index(flat, shape)
    i_ray = rays[i_vray]
    i_pt = i_ray // n_dir
    return dict(flat=flat, ray_origin=origins[index[i_pt]], point=points[i_pt],
                normal=normals[i_pt], direction=dirs[i_ray], alpha=alphas[i_ray],
                standoff=np.asarray(params.standoffs, float)[i_st],
                roll=np.asarray(params.rolls, float)[i_roll], preshape=i_pre)


def _random_samples(obj, params, n_preshapes, rng):
    import trimesh
    n = int(params.max_candidates or 1000)
    points, normals = np.zeros((0, 3)), np.zeros((0, 3))
    for _ in range(20):  # rejection of hidden faces; bodies of a compound rarely hide half
        sampled, faces = trimesh.sample.sample_surface(
            obj.mesh, n + n // 4 + 8, seed=int(rng.integers(2 ** 31)))
        face_normals = obj.mesh.face_normals[faces]
        if obj.mesh.body_count == 1:  # one closed body: no face is hidden inside the solid
            ok = np.ones(len(sampled), dtype=bool)
        else:
            ok = _outer_surface(obj.mesh, sampled, face_normals, params.margin)
        points = np.concatenate([points, sampled[ok]])
        normals = np.concatenate([normals, face_normals[ok]])
        if len(points) >= n:
            break
    points, normals = points[:n], normals[:n]
    n = len(points)
    dirs, alphas, _ = geometry.sample_cone(-normals, params.alpha_max, rng)
    reach = _exit_distance(points, -dirs, obj.bounds) + params.margin
    s = dict(flat=np.arange(n), ray_origin=points - reach[:, None] * dirs, point=points,
             normal=normals, direction=dirs, alpha=alphas,
             standoff=rng.choice(np.asarray(params.standoffs, float), n),
             roll=rng.uniform(0.0, 2 * np.pi, n), preshape=rng.integers(0, n_preshapes, n))
    if params.up is not None:   # only approaches a hand can follow above the support
        keep = dirs @ np.asarray(params.up) <= float(params.max_rise)
        s = {key: value[keep] for key, value in s.items()}
    return s


def generate_candidates(obj: 'ObjectModel', hand: Any, params: CandidateParams | None = None,
                        seed: int = 0) -> list[Candidate]:
    """Grasp candidates for an object and a hand.

    Parameters
    ----------
    obj : graspq_core.objects.ObjectModel (``id``, ``mesh``, ``bounds``, ``distance_max``)
    hand : any object with ``name``, ``preshapes`` and ``palm_offset``
    params : CandidateParams or None (Table 4.2 defaults)
    seed : int, the same seed gives the same candidates with the same ids

    Returns
    -------
    list of Candidate, in ascending id order
    """
    params = (params or CandidateParams()).validate()
    preshapes = _preshapes(hand)
    palm_offset = float(getattr(hand, 'palm_offset', 0.0))
    rng = np.random.default_rng(seed)
    sampler = _ray_samples if params.method == 'rays' else _random_samples
    with MESH_LOCK:
        s = sampler(obj, params, len(preshapes), rng)
    if s is None or len(s['flat']) == 0:
        return []
    positions, rotations = hand_poses(s['point'], s['direction'], s['standoff'], s['roll'],
                                      palm_offset)
    quaternions = Rotation.from_matrix(rotations).as_quat()
    prefix = _id_prefix(obj, hand, params, seed)
    width = max(len(str(int(s['flat'].max()))), 6)
    out = []
    for i, flat in enumerate(s['flat']):
        p = int(s['preshape'][i])
        out.append(Candidate(
            id=f'{prefix}-{int(flat):0{width}d}', object_id=obj.id, hand=hand.name,
            pose=Pose(positions[i], quaternions[i], 'object'), preshape=dict(preshapes[p]),
            preshape_index=p,
            approach={'ray_origin': s['ray_origin'][i], 'surface_point': s['point'][i],
                      'surface_normal': s['normal'][i], 'direction': s['direction'][i],
                      'alpha': float(s['alpha'][i]), 'standoff': float(s['standoff'][i]),
                      'roll': float(s['roll'][i])}))
    return out

