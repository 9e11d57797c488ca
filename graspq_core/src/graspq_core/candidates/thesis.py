"""The thesis's sampler: approach rays (thesis section 3.4, Table 4.2) and plain random sampling.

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
from dataclasses import asdict
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.spatial.transform import Rotation

from graspq_core import geometry
from graspq_core.candidates.params import Candidate, CandidateParams
from graspq_core.candidates.rays import MESH_LOCK, box_rays, cast_rays, exit_distance
from graspq_core.types import Pose

if TYPE_CHECKING:
    from graspq_core.objects.model import ObjectModel

#: the fields of CandidateParams only the table sampler reads: they are not part of a thesis id
TABLE_FIELDS = ('sampler', 'support_margin', 'pregrasp_clearance', 'n_azimuths', 'elevations',
                'heights', 'roll_offsets')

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
    for name in TABLE_FIELDS:   # the ids stay what they were before the table sampler came
        del fields[name]
    fields['standoffs'] = params.standoff_values()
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


def _outer_surface(mesh, points, normals, margin):
    # Sampled points on faces hidden inside a compound mesh (touching or overlapping parts) are
    # not graspable: keep a point only if a ray from outside along its normal hits it first. The
    # check rays start just outside the bounding box: short rays keep the ray search cheap.
    reach = exit_distance(points, normals, mesh.bounds) + margin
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
    shape = (len(rays), len(params.standoff_values()), len(params.rolls), n_preshapes)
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
                standoff=np.asarray(params.standoff_values(), float)[i_st],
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
    reach = exit_distance(points, -dirs, obj.bounds) + params.margin
    s = dict(flat=np.arange(n), ray_origin=points - reach[:, None] * dirs, point=points,
             normal=normals, direction=dirs, alpha=alphas,
             standoff=rng.choice(np.asarray(params.standoff_values(), float), n),
             roll=rng.uniform(0.0, 2 * np.pi, n), preshape=rng.integers(0, n_preshapes, n))
    if params.up is not None:   # only approaches a hand can follow above the support
        keep = dirs @ np.asarray(params.up) <= float(params.max_rise)
        s = {key: value[keep] for key, value in s.items()}
    return s


def generate(obj: 'ObjectModel', hand: Any, params: CandidateParams, seed: int = 0
             ) -> list[Candidate]:
    """The thesis's grasp candidates for an object and a hand.

    Parameters
    ----------
    obj : graspq_core.objects.ObjectModel (``id``, ``mesh``, ``bounds``, ``distance_max``)
    hand : any object with ``name``, ``preshapes`` and ``palm_offset``
    params : CandidateParams, validated (``sampler='thesis'``; Table 4.2 defaults)
    seed : int, the same seed gives the same candidates with the same ids

    Returns
    -------
    list of Candidate, in ascending id order
    """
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

