"""The ten metrics of a grasp or of a batch of grasps, with force closure, normalisation, grades.

The raw metrics come from :mod:`graspq_core.metrics.kernel`; large batches are split over a
process pool (:mod:`graspq_core.metrics.parallel`); this module normalises, grades and packs them
into :class:`MetricResult`.
"""

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from graspq_core.constants import CONE_EDGES, FRICTION, METRIC_NAMES
from graspq_core.engine import default_jobs
from graspq_core.engine import progress as engine_progress
from graspq_core.errors import InputError
from graspq_core.metrics import parallel
from graspq_core.metrics.inputs import check_grasp
from graspq_core.metrics.kernel import RawBatch, raw_batch
from graspq_core.metrics.normalization import GRADES, Normalizer

if TYPE_CHECKING:
    from graspq_core.types import Joint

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
    error: str | None = None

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


# --------------------------------------------------------------------------- results

def _results(raw, normalizer):
    values, closure, area, volume, n_contacts = (raw.values, raw.closure, raw.area, raw.volume,
                                                 raw.n_contacts)
    normalizer = normalizer or Normalizer.default()
    with np.errstate(invalid='ignore', divide='ignore'):
        normalized = normalizer.transform(values)
    codes = normalizer.grade_codes(normalized)
    results = [MetricResult(values[i], normalized[i], codes[i], bool(closure[i]), float(area[i]),
                            float(volume[i]), int(n_contacts[i]))
               for i in range(len(values))]
    for i, message in raw.errors:
        results[i].values[:] = np.nan
        results[i].normalized_values[:] = np.nan
        results[i].grade_codes[:] = -1
        results[i].error = message
    return results


def evaluate_grasp(points: ArrayLike, normals: ArrayLike, center: ArrayLike, distance_max: float,
                   joints: 'Sequence[Joint] | None' = None,
                   contact_joints: Sequence[Sequence[int]] | None = None,
                   area_max: float | None = None, volume_max: float | None = None,
                   friction: float = FRICTION, cone_edges: int = CONE_EDGES,
                   normalizer: Normalizer | None = None) -> MetricResult:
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


def evaluate_input(grasp: Any, normalizer: Normalizer | None = None) -> MetricResult:
    """The ten metrics of one batch-style item (:class:`GraspInput`, JSON-form or keyword dict).

    Raises
    ------
    InputError
        On malformed input.
    """
    raw = raw_batch([grasp])
    if raw.errors:
        raise InputError(raw.errors[0][1])
    return _results(raw, normalizer)[0]


# --------------------------------------------------------------------------- batches

def evaluate_batch(grasps: Iterable[Any], jobs: int | None = None,
                   normalizer: Normalizer | None = None, errors: str = 'store',
                   progress: bool = False, chunk_size: int | None = None) -> list[MetricResult]:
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
    jobs = default_jobs(jobs)
    count = len(grasps)
    cold = not parallel.has_pool(jobs)
    if jobs == 1 or count < PARALLEL_MIN or (cold and count < COLD_POOL_MIN):
        raw = _serial(grasps, progress, chunk_size)
    else:
        raw = _parallel(grasps, jobs, progress, chunk_size)
    if errors == 'raise' and raw.errors:
        index, message = raw.errors[0]
        raise InputError(f'grasp {index}: {message}')
    return _results(raw, normalizer)


def _chunks(count, jobs, chunk_size):
    size = chunk_size or max(16, min(512, math.ceil(count / (8 * jobs))))
    return list(range(0, count, size)), size


def _serial(grasps, progress, chunk_size):
    if not progress or not grasps:
        return raw_batch(grasps)
    offsets, size = _chunks(len(grasps), 1, chunk_size)
    parts = []
    with engine_progress(len(grasps), 'metrics', 'grasp', progress) as bar:
        for start in offsets:
            parts.append(raw_batch(grasps[start:start + size]))
            bar.update(len(parts[-1].values))
    return RawBatch.concatenate(parts, offsets)


def _parallel(grasps, jobs, progress, chunk_size):
    with engine_progress(len(grasps), 'metrics', 'grasp', progress) as bar:
        raw = parallel.run(grasps, jobs, chunk_size, on_chunk=bar.update)
    return raw if raw is not None else _serial(grasps, progress, chunk_size)
