"""Per-hand constants of the normalised metrics: ``area_max`` (QB2) and ``volume_max`` (QC2).

``area_max``: the thesis's "area of the polygon when the manipulator is open in a plane with the
joints at their maximum aperture limits" (eq. 2.26). The hand is set to each preshape with the
joints of its YAML ``open`` section (fingers straight out); the fingertip points of the YAML
``fingers.<name>.tip`` are projected onto the palm plane (hand x-y) and the area of their convex
hull is taken; the largest over the preshapes is ``area_max``.

``volume_max``: the thesis estimates the upper limit of QC2 (the volume of the grasp wrench hull)
by Monte Carlo. Here: random closures of the hand on random primitive objects (spheres, cylinders
and boxes of 2-12 cm, sized to the hand), each candidate from the approach-ray generator sampled at
random, closed by :func:`graspq_core.closure.close_candidate`; QC2 raw of every closure is computed
with the metrics (``MetricResult.hull_volume``, the QC2 numerator); ``volume_max`` is the largest
value seen.
"""

import numpy as np
import pybullet as pb
from scipy.spatial import ConvexHull, QhullError
from scipy.spatial.transform import Rotation

from graspq_core.hands.bullet import HandBody


def tip_points(hand, config, client):
    """Fingertip points of a configuration, in the hand base frame.

    Parameters
    ----------
    hand : HandModel
    config : dict joint -> value
    client : int, pybullet client

    Returns
    -------
    (k, 3) float, metres
    """
    hb = HandBody(hand, client)
    try:
        hb.place((0, 0, 0), (0, 0, 0, 1))
        hb.reset(config)
        points = []
        for finger in hand.description.get('fingers', {}).values():
            link = finger['links'][-1]
            tips = np.atleast_2d(np.asarray(finger['tip'], dtype=float))
            state = pb.getLinkState(hb.body, hb.index['link:' + link],
                                    computeForwardKinematics=True, physicsClientId=client)
            rot = Rotation.from_quat(state[5]).as_matrix()
            points.extend(np.asarray(state[4]) + tips @ rot.T)
        return np.array(points)
    finally:
        pb.removeBody(hb.body, physicsClientId=client)


def polygon_area(points_2d):
    """Area of the convex hull of planar points, m^2 (0 for fewer than 3 or collinear)."""
    if len(points_2d) < 3:
        return 0.0
    try:
        return float(ConvexHull(points_2d).volume)
    except QhullError:
        return 0.0


def area_max(hand):
    """Contact-polygon area of the fully opened hand, m^2 (see the module docstring)."""
    client = pb.connect(pb.DIRECT)
    try:
        best = 0.0
        for shape in hand.preshapes:
            config = dict(shape)
            config.update(hand.description.get('open', {}))
            best = max(best, polygon_area(tip_points(hand, config, client)[:, :2]))
        return best
    finally:
        pb.disconnect(client)


def random_objects(hand, rng, count):
    """Random primitive objects sized for a hand: list of ObjectModel."""
    import trimesh

    from graspq_core.objects import make_object
    objects = []
    for i in range(count):
        kind = ('sphere', 'cylinder', 'box')[i % 3]
        if kind == 'sphere':
            mesh = trimesh.creation.icosphere(subdivisions=2, radius=rng.uniform(0.015, 0.06))
        elif kind == 'cylinder':
            mesh = trimesh.creation.cylinder(radius=rng.uniform(0.01, 0.05),
                                             height=rng.uniform(0.04, 0.2), sections=24)
        else:
            mesh = trimesh.creation.box(extents=rng.uniform(0.02, 0.12, size=3))
        objects.append(make_object(mesh, density=500.0, id=f'mc_{kind}_{i}'))
    return objects


def volume_max(hand, n_objects=12, per_object=40, seed=0, progress=False):
    """Monte Carlo estimate of the largest grasp wrench hull volume (QC2 raw) of a hand.

    Parameters
    ----------
    hand : HandModel
    n_objects : int, random primitive objects
    per_object : int, random candidates closed on each
    seed : int
    progress : bool, tqdm bar on stderr

    Returns
    -------
    value : float, the largest hull volume seen (NaN when no closure gave a hull)
    stats : dict: closures, with_hull, p50, p90, max
    """
    import sys

    from tqdm import tqdm

    from graspq_core.candidates import CandidateParams, generate_candidates
    from graspq_core.closure import close_candidate

    rng = np.random.default_rng(seed)
    values, closures = [], 0
    objects = random_objects(hand, rng, n_objects)
    bar = tqdm(total=n_objects * per_object, file=sys.stderr, disable=not progress,
               desc=f'volume_max {hand.name}')
    for k, obj in enumerate(objects):
        params = CandidateParams(sampler='thesis', max_candidates=per_object, method='random')
        for cand in generate_candidates(obj, hand, params, seed=seed + k):
            r = close_candidate(obj, hand, cand)
            closures += 1
            bar.update(1)
            if r.metrics is not None:
                q = r.metrics.hull_volume
                if np.isfinite(q) and q > 0:
                    values.append(q)
    bar.close()
    volumes = np.array(values)
    stats = {'closures': closures, 'with_hull': int(volumes.size),
             'p50': float(np.median(volumes)) if volumes.size else float('nan'),
             'p90': float(np.percentile(volumes, 90)) if volumes.size else float('nan'),
             'max': float(volumes.max()) if volumes.size else float('nan')}
    return stats['max'], stats


def write_constants(hand, values):
    """Store constants in the hand's YAML, keeping its comments.

    Parameters
    ----------
    hand : HandModel
    values : dict, e.g. {'area_max': 0.036, 'volume_max': 0.02}

    Returns
    -------
    Path of the YAML written
    """
    import re

    from graspq_core.errors import InputError
    path = hand.urdf_path.parent / 'hand.yaml'
    text = path.read_text()
    for key, value in values.items():
        pattern = re.compile(rf'^(\s+{key}:)\s*[^#\n]*', re.MULTILINE)
        if not pattern.search(text):
            raise InputError(f'{path} has no constants.{key} line to update')
        text = pattern.sub(rf'\g<1> {value:.6g}', text, count=1)
    path.write_text(text)
    hand.description.setdefault('constants', {}).update(values)
    return path
