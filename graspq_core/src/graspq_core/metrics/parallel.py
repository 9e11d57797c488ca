"""Spreading a metrics batch over a process pool.

Pickling numpy arrays one by one costs more than evaluating a small grasp, so the parent packs the
grasps of each chunk into a handful of concatenated arrays (JSON-form dicts, cheap to pickle, go
as they are). The parent runs only the cheap half of the checks (shapes, types, indices); the
workers finish them (finite values, non-zero normals and axes, limits). Chunks are submitted as
soon as they are packed, so the parent's work overlaps the workers'. The pool uses ``spawn``
(workers must not inherit the threads or pybullet clients of the caller) and is kept for later
batches; a script that calls :func:`evaluate_batch` at import time (no
``if __name__ == '__main__'`` guard) cannot start spawn workers, and then the batch runs in the
calling process with a warning.
"""

import sys
from concurrent.futures.process import BrokenProcessPool
from typing import Any

import numpy as np

from graspq_core.engine import EngineUnavailable, LocalEngine
from graspq_core.errors import InputError
from graspq_core.metrics.inputs import GraspInput, as_grasp_input
from graspq_core.metrics.kernel import RawBatch, raw_batch

#: The metrics' engines, one per worker count, kept for later batches (:func:`shutdown`).
_ENGINES: dict[Any, Any] = {}
_FIELDS = ('points', 'normals', 'joint_origin', 'joint_axis', 'joint_revolute',
           'joint_position', 'joint_lower', 'joint_upper')


def pack(grasps):
    """Concatenate checked grasps into a dict of a few arrays (cheap to pickle).

    Parameters
    ----------
    grasps : list of GraspInput

    Returns
    -------
    dict name -> ndarray; :func:`unpack` inverts it
    """
    def optional(value):
        return np.nan if value is None else value

    def cat(name, width):
        parts = [getattr(g, name) for g in grasps if getattr(g, name) is not None]
        shape = (0, width) if width else (0,)
        return np.concatenate(parts) if parts else np.zeros(shape)

    packed = {
        'n': np.array([g.n_contacts for g in grasps], dtype=int),
        'q': np.array([g.n_joints for g in grasps], dtype=int),
        'cone_edges': np.array([g.cone_edges for g in grasps], dtype=int),
        'center': np.array([g.center for g in grasps], dtype=float).reshape(-1, 3),
        'distance_max': np.array([g.distance_max for g in grasps], dtype=float),
        'friction': np.array([g.friction for g in grasps], dtype=float),
        'area_max': np.array([optional(g.area_max) for g in grasps], dtype=float),
        'volume_max': np.array([optional(g.volume_max) for g in grasps], dtype=float),
        'has_contact_joints': np.array([g.contact_joints is not None for g in grasps], bool),
        'contact_joints': np.concatenate(
            [g.contact_joints.ravel() for g in grasps if g.contact_joints is not None]
            or [np.zeros(0, bool)]),
    }
    for name in _FIELDS:
        packed[name] = cat(name, 3 if name in ('points', 'normals', 'joint_origin',
                                               'joint_axis') else 0)
    return packed


def unpack(packed):
    """The list of GraspInput (views into ``packed``) that :func:`pack` packed."""
    grasps = []
    c = j = k = 0
    for b, (n, q) in enumerate(zip(packed['n'].tolist(), packed['q'].tolist())):
        grasp = GraspInput(packed['points'][c:c + n], packed['normals'][c:c + n],
                           packed['center'][b], float(packed['distance_max'][b]),
                           friction=float(packed['friction'][b]),
                           cone_edges=int(packed['cone_edges'][b]))
        area, volume = float(packed['area_max'][b]), float(packed['volume_max'][b])
        grasp.area_max = None if np.isnan(area) else area
        grasp.volume_max = None if np.isnan(volume) else volume
        if q:
            for name in _FIELDS[2:]:
                setattr(grasp, name, packed[name][j:j + q])
            if packed['has_contact_joints'][b]:
                grasp.contact_joints = packed['contact_joints'][k:k + n * q].reshape(n, q)
                k += n * q
        grasps.append(grasp)
        c += n
        j += q
    return grasps


def _work(packed, raw_items):
    return raw_batch(unpack(packed) + raw_items)


def has_pool(jobs):
    """Whether a pool of ``jobs`` workers is already running."""
    return jobs in _ENGINES and _ENGINES[jobs].started


def _engine(jobs):
    if jobs not in _ENGINES:
        _ENGINES[jobs] = LocalEngine(jobs)
    return _ENGINES[jobs]


def shutdown():
    """Stop every worker pool of the metrics."""
    while _ENGINES:
        _ENGINES.popitem()[1].close()


def _prepare(items, start):
    """Split one chunk into packed checked grasps, raw JSON dicts and errors (global indices)."""
    checked, checked_idx, raw, raw_idx, errors = [], [], [], [], []
    for i, item in enumerate(items, start):
        if isinstance(item, dict) and 'contacts' in item:
            raw.append(item)
            raw_idx.append(i)
            continue
        try:
            checked.append(as_grasp_input(item, check=False))    # the workers validate
            checked_idx.append(i)
        except InputError as exc:
            errors.append((i, str(exc)))
    return pack(checked), raw, checked_idx + raw_idx, errors


def chunk_bounds(count, jobs, size=None, smallest=8):
    """(start, stop) of each chunk: ``size`` each if given, else shrinking ("guided") chunks.

    Guided chunks take a quarter of the remaining share of a worker each time, so the last ones are
    small and the workers finish together without paying per-chunk overhead all along.
    """
    bounds, start = [], 0
    while start < count:
        step = size or max(smallest, min(512, (count - start) // (4 * jobs)))
        bounds.append((start, min(count, start + step)))
        start += step
    return bounds


def run(items, jobs, size=None, on_chunk=None):
    """Evaluate ``items`` on ``jobs`` workers, in chunks of ``size`` (None: guided chunks).

    Returns
    -------
    RawBatch of all items in order, or None when the workers could not run
    """
    out = RawBatch.empty(len(items))
    engine = _engine(jobs)
    pending = []
    try:
        for start, stop in chunk_bounds(len(items), jobs, size):
            packed, raw, order, errors = _prepare(items[start:stop], start)
            out.errors.extend(errors)
            pending.append((engine.submit(_work, packed, raw), order, stop - start))
        for future, order, count in pending:
            out.put(order, future.result())
            if on_chunk:
                on_chunk(count)
    except (EngineUnavailable, BrokenProcessPool):
        _ENGINES.pop(jobs, None).close()
        print('graspq metrics: warning: the process pool could not start (is the caller '
              "guarded by if __name__ == '__main__'?); evaluating in this process",
              file=sys.stderr)
        return None
    out.errors.sort()
    return out
