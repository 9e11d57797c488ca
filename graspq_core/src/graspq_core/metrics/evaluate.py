"""The ten metrics of a grasp or of a batch of grasps, with force closure, normalisation, grades.

Batches are grouped by contact count and cone size and evaluated as stacked arrays (frames, G and
its SVD, polygons, wrenches, Jacobians), leaving one Qhull call per grasp as the only per-grasp
cost. Large batches are split over a process pool.
"""

from dataclasses import dataclass
import math
import os
import sys

import numpy as np

from graspq_core.errors import InputError
from graspq_core.metrics.contact_polygon import centroid_metric, polygon_metrics, triangle_metrics
from graspq_core.metrics.frames import contact_frames
from graspq_core.metrics.grasp_matrix import grasp_matrix_from_frames, singular_value_metrics
from graspq_core.metrics.hand_configuration import (grasp_jacobian_from_svd, hand_jacobian,
                                                    inverse_condition, posture_metric)
from graspq_core.metrics.inputs import as_grasp_input, check_grasp
from graspq_core.metrics.normalization import GRADES, METRIC_NAMES, Normalizer
from graspq_core.metrics.wrench_space import is_flat, wrench_hull, wrenches_from_frames

#: Batches smaller than this run in the calling process (a pool costs more than it saves).
PARALLEL_MIN = 64
#: Starting the pool (spawning workers that import numpy and scipy) takes about a second, so the
#: first pool is only started for batches at least this large.
COLD_POOL_MIN = 1000
_COLUMNS = {name: m for m, name in enumerate(METRIC_NAMES)}


@dataclass(slots=True)
class MetricResult:
    """The metrics of one grasp.

    values : (10,) float, raw metrics in :data:`METRIC_NAMES` order (NaN when undefined or when
        their input is missing)
    normalized_values : (10,) float
    grade_codes : (10,) int, indices into :data:`GRADES`, -1 for none
    force_closure : bool, the origin strictly inside the hull of the primitive wrenches
    polygon_area : float, m^2, area of the contact polygon (NaN below three contacts)
    hull_volume : float, 6-D volume of CW (the QC2 numerator)
    n_contacts : int
    error : str or None, why this batch entry could not be evaluated (everything else is NaN)
    """

    values: np.ndarray
    normalized_values: np.ndarray
    grade_codes: np.ndarray
    force_closure: bool = False
    polygon_area: float = math.nan
    hull_volume: float = math.nan
    n_contacts: int = 0
    error: str = None

    @property
    def raw(self):
        """dict name -> float."""
        return dict(zip(METRIC_NAMES, self.values.tolist()))

    @property
    def normalized(self):
        """dict name -> float."""
        return dict(zip(METRIC_NAMES, self.normalized_values.tolist()))

    @property
    def grade(self):
        """dict name -> 'bad' | 'fair' | 'good' | 'great' | None."""
        return {name: (GRADES[c] if c >= 0 else None)
                for name, c in zip(METRIC_NAMES, self.grade_codes.tolist())}

    def to_dict(self):
        """The JSON form of ``graspq metrics``: NaN becomes None; an error entry is the error."""
        if self.error is not None:
            return {'error': self.error}
        out = {name: _json_float(v) for name, v in zip(METRIC_NAMES, self.values.tolist())}
        out['force_closure'] = bool(self.force_closure)
        out['normalized'] = {name: _json_float(v)
                             for name, v in zip(METRIC_NAMES, self.normalized_values.tolist())}
        out['grade'] = self.grade
        return out


def _json_float(value):
    return value if math.isfinite(value) else None


# --------------------------------------------------------------------------- raw evaluation

def _group_metrics(grasps):
    """Raw metrics of grasps that share contact count and cone size.

    Returns
    -------
    values : (B, 10) float, closure : (B,) bool, area : (B,) float, volume : (B,) float
    """
    n, m = grasps[0].n_contacts, grasps[0].cone_edges
    count = len(grasps)
    points = np.stack([g.points for g in grasps])
    normals = np.stack([g.normals for g in grasps])
    center = np.stack([g.center for g in grasps])
    rho = np.array([g.distance_max for g in grasps])
    mu = np.array([g.friction for g in grasps])
    values = np.full((count, len(METRIC_NAMES)), np.nan)

    frames = contact_frames(points, normals, center, rho, cone_edges=m)
    g = grasp_matrix_from_frames(points, frames, center, rho)
    u, s, vt = np.linalg.svd(g, full_matrices=False)
    values[:, 0], values[:, 1], values[:, 2] = singular_value_metrics(s, 3 * n)
    values[:, 3] = centroid_metric(points, center, rho)

    area = np.full(count, np.nan)
    if n == 3:
        area, values[:, 5] = triangle_metrics(points)
    elif n > 3:
        for b in range(count):
            area[b], values[b, 5] = polygon_metrics(points[b])
    area_max = np.array([np.nan if g.area_max is None else g.area_max for g in grasps])
    values[:, 4] = area / area_max

    wrenches = wrenches_from_frames(points, frames, center, rho, mu, m)
    flat = is_flat(wrenches)
    closure = np.zeros(count, dtype=bool)
    qc1 = np.zeros(count)
    volume = np.zeros(count)
    for b in range(count):
        closure[b], qc1[b], volume[b] = wrench_hull(wrenches[b], flat=bool(flat[b]))
    volume_max = np.array([np.nan if g.volume_max is None else g.volume_max for g in grasps])
    values[:, 6] = qc1
    values[:, 7] = volume / volume_max

    _hand_metrics(grasps, points, frames, u, s, vt, values)
    return values, closure, area, volume


def _hand_metrics(grasps, points, frames, u, s, vt, values):
    """QD1 and QD2 in place, stacked over grasps with the same number of joints."""
    by_joints = {}
    for b, grasp in enumerate(grasps):
        if grasp.n_joints:
            by_joints.setdefault(grasp.n_joints, []).append(b)
    for idx in by_joints.values():
        sub = [grasps[b] for b in idx]
        values[idx, 8] = posture_metric(np.stack([g.joint_position for g in sub]),
                                        np.stack([g.joint_lower for g in sub]),
                                        np.stack([g.joint_upper for g in sub]))
        known = [b for b in idx if grasps[b].contact_joints is not None]
        if not known:
            continue
        sub = [grasps[b] for b in known]
        jac = hand_jacobian(points[known], frames[known],
                            np.stack([g.joint_origin for g in sub]),
                            np.stack([g.joint_axis for g in sub]),
                            np.stack([g.joint_revolute for g in sub]),
                            np.stack([g.contact_joints for g in sub]))
        gj = grasp_jacobian_from_svd(u[known], s[known], vt[known], jac)
        values[known, 9] = inverse_condition(gj)


def _empty_raw(count):
    """The ``_raw_batch`` tuple of ``count`` grasps not evaluated yet."""
    return (np.full((count, len(METRIC_NAMES)), np.nan), np.zeros(count, dtype=bool),
            np.full(count, np.nan), np.full(count, np.nan), np.zeros(count, dtype=int), [])


_CONTROLLER = []


def _single_thread_blas():
    """Context keeping BLAS to one thread: every product here is small, and BLAS threads only
    spin against each other (and against the pool's other workers), several times slower."""
    if not _CONTROLLER:
        from threadpoolctl import ThreadpoolController
        _CONTROLLER.append(ThreadpoolController())
    return _CONTROLLER[0].limit(limits=1, user_api='blas')


def _raw_batch(items):
    """Check and evaluate batch items; bad items get an error message instead of values.

    Returns
    -------
    values : (N, 10) float, closure : (N,) bool, area, volume : (N,) float,
    n_contacts : (N,) int, errors : list of (index, message)
    """
    with _single_thread_blas():
        return _raw_batch_unlimited(items)


def _raw_batch_unlimited(items):
    values, closure, area, volume, n_contacts, errors = _empty_raw(len(items))
    groups = {}
    grasps = {}
    for i, item in enumerate(items):
        try:
            grasp = as_grasp_input(item)
        except InputError as exc:
            errors.append((i, str(exc)))
            continue
        grasps[i] = grasp
        n_contacts[i] = grasp.n_contacts
        groups.setdefault((grasp.n_contacts, grasp.cone_edges), []).append(i)
    for idx in groups.values():
        try:
            out = _group_metrics([grasps[i] for i in idx])
        except (np.linalg.LinAlgError, FloatingPointError, ValueError):
            if len(idx) == 1:
                errors.append((idx[0], f'numerical failure: {sys.exc_info()[1]}'))
                continue
            # Isolate the grasp that broke the stacked evaluation.
            for i in idx:
                sub = _raw_batch_unlimited([grasps[i]])
                values[i], closure[i], area[i], volume[i] = (a[0] for a in sub[:4])
                errors.extend((i, msg) for _, msg in sub[5])
            continue
        values[idx], closure[idx], area[idx], volume[idx] = out
    errors.sort()
    return values, closure, area, volume, n_contacts, errors


# --------------------------------------------------------------------------- results

def _results(raw, normalizer):
    values, closure, area, volume, n_contacts, errors = raw
    normalizer = normalizer or Normalizer.default()
    with np.errstate(invalid='ignore', divide='ignore'):
        normalized = normalizer.transform(values)
    codes = normalizer.grade_codes(normalized)
    results = [MetricResult(values[i], normalized[i], codes[i], bool(closure[i]), float(area[i]),
                            float(volume[i]), int(n_contacts[i]))
               for i in range(len(values))]
    for i, message in errors:
        results[i].values[:] = np.nan
        results[i].normalized_values[:] = np.nan
        results[i].grade_codes[:] = -1
        results[i].error = message
    return results


def evaluate_grasp(points, normals, center, distance_max, joints=None, contact_joints=None,
                   area_max=None, volume_max=None, friction=0.4, cone_edges=8, normalizer=None):
    """The ten metrics of one grasp.

    Parameters
    ----------
    points : (n, 3) float, metres, contact points
    normals : (n, 3) float, contact normals into the object (normalised here)
    center : (3,) float, metres, object reference point p (bounding-box centre)
    distance_max : float, metres, > 0, largest distance from p to a bounding-box corner
    joints : list of :class:`graspq_core.types.Joint` or None, in the frame of ``points``
    contact_joints : list of sequences of int or None, joints moving each contact
    area_max, volume_max : float or None, per-hand constants for QB2 and QC2
    friction : float, Coulomb mu
    cone_edges : int, edges per linearised friction cone
    normalizer : :class:`Normalizer` or None for the thesis thresholds

    Returns
    -------
    MetricResult

    Raises
    ------
    InputError
        On malformed input (shapes, NaN, zero normals, distance_max <= 0, bad joints).
    """
    grasp = check_grasp(points, normals, center, distance_max, joints, contact_joints,
                        area_max, volume_max, friction, cone_edges)
    return evaluate_input(grasp, normalizer)


def evaluate_input(grasp, normalizer=None):
    """The ten metrics of one batch-style item (:class:`GraspInput`, JSON-form or keyword dict).

    Raises
    ------
    InputError
        On malformed input.
    """
    raw = _raw_batch([grasp])
    if raw[5]:
        raise InputError(raw[5][0][1])
    return _results(raw, normalizer)[0]


# --------------------------------------------------------------------------- batches

def _concat(parts, offsets):
    values = np.concatenate([p[0] for p in parts])
    closure = np.concatenate([p[1] for p in parts])
    area = np.concatenate([p[2] for p in parts])
    volume = np.concatenate([p[3] for p in parts])
    n_contacts = np.concatenate([p[4] for p in parts])
    errors = [(start + i, msg) for p, start in zip(parts, offsets) for i, msg in p[5]]
    return values, closure, area, volume, n_contacts, errors


def evaluate_batch(grasps, jobs=None, normalizer=None, errors='store', progress=False,
                   chunk_size=None):
    """The ten metrics of many grasps, on all cores for large batches.

    Parameters
    ----------
    grasps : sequence of items, each a JSON-form dict (with ``"contacts"``), a dict of
        :func:`evaluate_grasp` keyword arrays (with ``"points"``) or a :class:`GraspInput`
    jobs : int or None
        Worker processes; None for ``os.cpu_count()``, 1 to stay in this process. Batches under
        :data:`PARALLEL_MIN` grasps stay in this process, and so do batches under
        :data:`COLD_POOL_MIN` while no pool of ``jobs`` workers has been started yet.
    normalizer : :class:`Normalizer` or None for the thesis thresholds
    errors : {'store', 'raise'}
        'store' puts the message of a malformed grasp in its result's ``error`` and goes on;
        'raise' raises :class:`InputError` for the first one.
    progress : bool, show a tqdm bar on stderr
    chunk_size : int or None, grasps per worker task (None: shrinking chunks)

    Returns
    -------
    list of MetricResult, in input order
    """
    if errors not in ('store', 'raise'):
        raise InputError(f"errors must be 'store' or 'raise', got {errors!r}")
    grasps = list(grasps)
    jobs = (os.cpu_count() or 1) if jobs is None else int(jobs)
    if jobs < 1:
        raise InputError(f'jobs must be >= 1, got {jobs}')
    count = len(grasps)
    from graspq_core.metrics import parallel
    cold = not parallel.has_pool(jobs)
    if jobs == 1 or count < PARALLEL_MIN or (cold and count < COLD_POOL_MIN):
        raw = _serial(grasps, progress, chunk_size)
    else:
        raw = _parallel(grasps, jobs, progress, chunk_size)
    if errors == 'raise' and raw[5]:
        index, message = raw[5][0]
        raise InputError(f'grasp {index}: {message}')
    return _results(raw, normalizer)


def _chunks(count, jobs, chunk_size):
    size = chunk_size or max(16, min(512, math.ceil(count / (8 * jobs))))
    return list(range(0, count, size)), size


def _progress(total, enabled):
    from tqdm import tqdm
    return tqdm(total=total, file=sys.stderr, disable=None if enabled else True,
                unit='grasp', desc='metrics')


def _serial(grasps, progress, chunk_size):
    if not progress or not grasps:
        return _raw_batch(grasps)
    offsets, size = _chunks(len(grasps), 1, chunk_size)
    parts = []
    with _progress(len(grasps), progress) as bar:
        for start in offsets:
            parts.append(_raw_batch(grasps[start:start + size]))
            bar.update(len(parts[-1][0]))
    return _concat(parts, offsets)


def _parallel(grasps, jobs, progress, chunk_size):
    from graspq_core.metrics import parallel
    with _progress(len(grasps), progress) as bar:
        raw = parallel.run(grasps, jobs, chunk_size, on_chunk=bar.update)
    return raw if raw is not None else _serial(grasps, progress, chunk_size)
