"""The table sampler: grasp candidates for an object resting on a support (a table).

The thesis's generator (:mod:`.thesis`) was made for a floating object: its fully open hands come
from every side, and on a table most of them start under it or dig into it. This sampler builds
only hand poses that can exist above the support, shaped and turned to the object:

1. **The support.** ``up`` (the support's upward normal in the object frame, from the resting pose
   or the tracked pose) and the object's lowest point give the support plane; the footprint (the
   object's points projected on that plane) gives the horizontal principal axes.
2. **Approach directions** from above (straight down) and from the sides: ``n_azimuths``
   horizontal directions starting at the footprint's principal axes, each tilted down by every
   ``elevations`` angle below pi/2 (0: level). No direction rises.
3. **Aim and roll.** Side and oblique approaches aim at the object's vertical axis (through the
   footprint's centroid) at ``heights`` of its height, with the fingers closing horizontally
   across the approach; approaches from above aim at the centroid and a quarter of the footprint's
   length to either side along its major axis, with the fingers closing along the footprint's
   minor and major axes (aligned grasps hold far more often: 93 % vs 77 % robust in
   Balasubramanian et al.'s human-guided grasps). Every roll also gets ``roll_offsets`` and its
   half-turn (the lone finger or thumb on the other side).
4. **A pre-grasp shaped to the object** (:mod:`.pregrasp`): the spread from the cross-section the
   fingers close on (elongated, aspect >= :data:`ELONGATED`: fingers opposed; round: circle, and
   the other one as a variant), the flexion whose fingertip opening is the object's extent across
   the closing axis plus each ``pregrasp_clearance``: the fingers are pre-flexed instead of
   sticking out.
5. **Above the support by construction.** A level approach is raised until no link of the
   pre-grasp hand is within ``support_margin`` of the support plane (where the object is too low
   for that, the approach is not made); every candidate asks the closure's approach to stop
   ``support_margin`` short of the table (``approach['support_margin']``), so a hand coming down
   stops above it instead of being thrown away.
6. **Approach until contact, then close and squeeze** with the one closing model
   (:func:`graspq_core.closure.close_candidate`): the candidate pose puts the palm at the object's
   near surface along the approach, the closure comes from behind until the hand touches and
   backs off by each of ``standoffs`` (0: palm on the object; an opening wider than the object
   lets the palm meet it first, so grasps are enveloping where the object allows).

The product is subsampled uniformly to ``max_candidates`` (seeded). Candidate ids are
``<prefix>-<index>`` like the thesis sampler's, the prefix a digest of the object, hand, settings
and seed.
"""

import hashlib
import json
from dataclasses import asdict
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.spatial.transform import Rotation

from graspq_core.candidates.params import Candidate, CandidateParams
from graspq_core.candidates.pregrasp import pregrasp_family
from graspq_core.candidates.rays import MESH_LOCK
from graspq_core.types import Pose

if TYPE_CHECKING:
    from graspq_core.objects.model import ObjectModel

#: a cross-section at least this much longer than wide is elongated: fingers opposed across it
ELONGATED = 1.25
#: m, half-width of the slab of object points a pre-grasp is sized on (about a finger's width)
SLAB = 0.015
#: m, radius of the tube around an approach line whose points give the object's near surface
TUBE = 0.03
#: surface points sampled per object for the sizing (with its vertices)
SURFACE_POINTS = 3000
#: the fields of CandidateParams the table sampler reads (its ids depend on these alone)
FIELDS = ('sampler', 'max_candidates', 'up', 'standoffs', 'support_margin', 'pregrasp_clearance',
          'n_azimuths', 'elevations', 'heights', 'roll_offsets')


def surface_points(obj):
    """(n, 3) float, m: points on the object's surface in its frame (vertices and an even
    sample, the same for the same mesh), kept on the object.

    The vertices are the mesh's when it has at most the collision settings' ``max_faces``
    faces (every built-in object), else those of its bounded static collision mesh (within the
    settings' ``tolerance``, 1 mm): every candidate scans all the points, which took 10 s of
    ``graspq generate`` on an 80k-face mesh. The even sample is always of the mesh itself."""
    cached = getattr(obj, '_table_surface_points', None)
    if cached is not None:
        return cached
    import trimesh
    from graspq_core.objects.collision import DEFAULT_SETTINGS
    settings = getattr(obj, 'collision_settings', None) or DEFAULT_SETTINGS
    vertices = obj.mesh.vertices if len(obj.mesh.faces) <= settings.max_faces \
        else obj.collision.static_mesh.vertices
    with MESH_LOCK:
        sampled, _ = trimesh.sample.sample_surface(obj.mesh, SURFACE_POINTS, seed=0)
        points = np.concatenate([np.asarray(vertices, float), sampled])
    obj._table_surface_points = points
    return points


def support_frame(points, up):
    """The support plane and the footprint's axes of an object resting on ``up``.

    Parameters
    ----------
    points : (n, 3) float, m, object frame
    up : (3,) float, unit, the support's upward normal in the object frame

    Returns
    -------
    low, high : float, m, the lowest and highest point along ``up``
    centroid : (3,) float, m, the footprint's centroid on the support plane
    major, minor : (3,) float, unit, horizontal principal axes (longest extent first)
    """
    up = np.asarray(up, float)
    heights = points @ up
    low, high = float(heights.min()), float(heights.max())
    flat = points - np.outer(heights, up)
    center = flat.mean(axis=0)
    helper = np.array([1.0, 0.0, 0.0]) if abs(up[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(up, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(up, e1)
    uv = (flat - center) @ np.stack([e1, e2], axis=1)
    _, vectors = np.linalg.eigh(np.cov(uv.T) + 1e-12 * np.eye(2))
    major = vectors[0, 1] * e1 + vectors[1, 1] * e2    # eigh: largest eigenvalue last
    major /= np.linalg.norm(major)
    minor = np.cross(up, major)
    extent = uv @ np.array([vectors[:, 1], vectors[:, 0]]).T
    mid = (extent.max(axis=0) + extent.min(axis=0)) / 2
    centroid = center + mid[0] * major + mid[1] * minor + low * up
    return low, high, centroid, major, minor


def _extent(points, origin, axis, slab_axis, slab=SLAB):
    """(extent along ``axis``, offset of its middle from ``origin`` along ``axis``), m, of the
    points within ``slab`` of the plane through ``origin`` normal to ``slab_axis``; (0, 0) when
    none."""
    rel = points - origin
    near = np.abs(rel @ slab_axis) <= slab
    if not near.any():
        return 0.0, 0.0
    along = rel[near] @ axis
    return float(along.max() - along.min()), float((along.max() + along.min()) / 2)


def _rotation(approach, closing):
    """(3, 3) float, hand base frame in the object frame: +z along ``approach``, the pre-grasp's
    closing axis (hand frame, set later) mapped onto ``closing``."""
    z = approach / np.linalg.norm(approach)
    y = closing - (closing @ z) * z
    y /= np.linalg.norm(y)
    return np.stack([np.cross(y, z), y, z], axis=1)


def _spin(rotation, hand_axis):
    """The rotation turned about its +z so that the hand-frame ``hand_axis`` (the pre-grasp's
    closing axis, in the hand's xy plane) lies where the frame's +y is."""
    angle = np.arctan2(hand_axis[0], hand_axis[1])   # +y -> hand_axis is a turn by -angle
    c, s = np.cos(angle), np.sin(angle)
    turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return rotation @ turn


def _roll_about(axis, angle, vector):
    return Rotation.from_rotvec(axis * angle).apply(vector)


def approaches(params, up, major, minor):
    """The approach directions: list of (kind, direction (3,) unit, horizontal closing axis or
    None). ``kind`` is 'top', 'side' or 'oblique'."""
    out: list[tuple[str, np.ndarray, np.ndarray | None]] = []
    down = -np.asarray(up, float)
    if any(np.isclose(e, np.pi / 2) for e in params.elevations):
        out.append(('top', down, None))
    azimuths = np.arange(int(params.n_azimuths)) * 2 * np.pi / int(params.n_azimuths)
    for elevation in params.elevations:
        if np.isclose(elevation, np.pi / 2):
            continue
        for phi in azimuths:
            level = np.cos(phi) * major + np.sin(phi) * minor
            d = np.cos(elevation) * level + np.sin(elevation) * down
            out.append(('side' if np.isclose(elevation, 0.0) else 'oblique', d / np.linalg.norm(d),
                        np.cross(up, level)))
    return out


def _lowest(corners, rotation, position, up):
    """m: the lowest of the hand-frame ``corners`` (k, 3) along ``up`` at the hand pose."""
    return float((((corners @ rotation.T) + position) @ up).min())


def _shapes(family, width, aspect, clearances, level):
    """[(spread, PreGrasp, clearance)] for a cross-section ``width`` (m) across the closing axis
    and ``aspect`` (its length / width): the spread its shape asks for first, the other one as a
    variant, each sized with every clearance; a hand without spreads: its fixed preshapes.
    ``level``: the closing axis is horizontal and the approach not from above, so only the
    opposed spread keeps the fingers off the support (a circle or T puts one finger below)."""
    if not family.sized:
        return [(shape.spread, shape, 0.0) for shape in family.fixed]
    first = 'opposed' if aspect >= ELONGATED or level else 'circle'
    order = [first] + ([] if level else [n for n in ('circle', 'opposed') if n != first])
    spreads = [name for name in order if name in family.spreads][:2] or list(family.spreads)[:1]
    return [(name, family.sized_shape(name, width, c), c) for name in spreads for c in clearances]


def generate(obj: 'ObjectModel', hand: Any, params: CandidateParams, seed: int = 0
             ) -> list[Candidate]:
    """Table-sampler candidates for an object resting on a support (see the module docstring).

    Parameters
    ----------
    obj : ObjectModel (``mesh``, ``stable_poses``)
    hand : HandModel
    params : CandidateParams, validated, ``sampler='table'``; ``up`` None means the most
        probable resting pose's
    seed : int, the same seed gives the same candidates with the same ids

    Returns
    -------
    list of Candidate, in ascending id order
    """
    up = params.up
    if up is None:
        rest = np.asarray(obj.stable_poses()[0][0], float)
        up = rest[:3, :3].T @ np.array([0.0, 0.0, 1.0])
    up = np.asarray(up, float) / np.linalg.norm(up)
    points = surface_points(obj)
    low, high, centroid, major, minor = support_frame(points, up)
    height = high - low
    family = pregrasp_family(hand)
    palm = float(hand.palm_offset)
    margin = float(params.support_margin)
    support = low + margin
    pool = []
    for kind, d, level_axis in approaches(params, up, major, minor):
        if kind == 'top':
            length = float(np.ptp(points @ major))
            aims = [centroid + k * length / 4 * major for k in (0, -1, 1)]
            axes = [minor, major]
        else:
            aims = [centroid + (f * height) * up for f in params.heights] if kind == 'side' \
                else [centroid + (f * height) * up for f in params.heights[-2:]]
            axes = [level_axis]
        for aim in aims:
            for base_axis in axes:
                for offset in params.roll_offsets:
                    closing = _roll_about(d, offset, base_axis)
                    other = np.cross(d, closing)
                    width, middle = _extent(points, aim, closing, other)
                    depth_w, _ = _extent(points, aim, other, closing)
                    if width <= 0:
                        continue
                    line = aim + middle * closing   # through the middle of the section
                    aspect = max(width, depth_w) / max(min(width, depth_w), 1e-6)
                    for spread, shape, clearance in _shapes(family, width, aspect,
                                                            params.pregrasp_clearance,
                                                            kind != 'top'):
                        for flip in (0.0, np.pi):
                            pool.append((kind, d, closing, line, spread, shape, clearance,
                                         flip, offset))
    standoffs = params.standoff_values()
    out_rows = []
    for index, entry in enumerate(pool):
        kind, d, closing, line, spread, shape, clearance, flip, offset = entry
        rotation = _spin(_rotation(d, _roll_about(d, flip, closing)), shape.axis)
        center = rotation @ np.array([shape.center[0], shape.center[1], 0.0])
        # the palm at the object's near surface along the line through the opening's middle
        rel = points - line
        along = rel @ d
        radial = np.linalg.norm(rel - np.outer(along, d), axis=1)
        tube = along[radial <= TUBE]
        near = float(tube.min()) if len(tube) else -0.05
        position = line - center + (near - palm) * d
        lowest = _lowest(shape.corners, rotation, position, up)
        if kind == 'side' and lowest < support:
            lift = support - lowest + 1e-4   # raised until every link is clear of the support
            if (line + lift * up - centroid) @ up > height - 0.005:
                continue              # too low an object to be taken from the side here
            position = position + lift * up
        elif kind != 'side' and lowest < support:
            # coming down: start where the hand is still clear; its approach stops above the
            # support (approach['support_margin'])
            back = (support - lowest + 1e-4) / max(-(d @ up), 1e-6)
            position = position - back * d
        for standoff in standoffs:
            out_rows.append((index, kind, d, position, rotation, shape, spread, clearance,
                             standoff, flip, offset, line))
    if not out_rows:
        return []
    rng = np.random.default_rng(seed)
    total = len(out_rows)
    cap = params.max_candidates
    picked = np.sort(rng.choice(total, size=int(cap), replace=False)) \
        if cap is not None and total > int(cap) else np.arange(total)
    prefix = _id_prefix(obj, hand, params, seed)
    width = max(len(str(total - 1)), 6)
    quats = Rotation.from_matrix(np.array([out_rows[i][4] for i in picked])).as_quat()
    candidates = []
    for k, i in enumerate(picked):
        (_, kind, d, position, rotation, shape, spread, clearance, standoff, flip, offset,
         line) = out_rows[i]
        candidates.append(Candidate(
            id=f'{prefix}-{int(i):0{width}d}', object_id=obj.id, hand=hand.name,
            pose=Pose(np.asarray(position, float), quats[k], 'object'),
            preshape=dict(shape.joints), preshape_index=-1,
            approach={'ray_origin': np.asarray(position - 0.25 * d, float),
                      'surface_point': np.asarray(line, float),
                      'surface_normal': -np.asarray(d, float), 'direction': np.asarray(d, float),
                      'alpha': 0.0, 'standoff': float(standoff),
                      'roll': float(offset + flip), 'support_margin': margin,
                      'kind': kind, 'spread': str(spread), 'clearance': float(clearance)}))
    return candidates


def _id_prefix(obj, hand, params, seed):
    fields = {k: v for k, v in asdict(params).items() if k in FIELDS}
    fields['standoffs'] = params.standoff_values()
    key = json.dumps({'object': obj.id, 'hand': hand.name, 'seed': int(seed), 'sampler': 'table',
                      'pregrasp': hand.description.get('pregrasp'),
                      'params': {k: (list(v) if isinstance(v, tuple) else v)
                                 for k, v in fields.items()}},
                     sort_keys=True, default=float)
    return hashlib.sha1(key.encode()).hexdigest()[:8]
