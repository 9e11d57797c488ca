"""The raw metrics of batches of checked grasps: the evaluation kernel.

Grasps are grouped by contact count and cone size and evaluated as stacked arrays (frames, G and
its SVD, polygons, wrenches, Jacobians), leaving one Qhull call per grasp as the only per-grasp
cost. :func:`raw_batch` is what both the calling process and the pool's workers
(:mod:`graspq_core.metrics.parallel`) run; it returns a :class:`RawBatch`.
"""

import sys
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from graspq_core.constants import METRIC_NAMES
from graspq_core.errors import InputError
from graspq_core.metrics.contact_polygon import centroid_metric, polygon_metrics, triangle_metrics
from graspq_core.metrics.frames import contact_frames
from graspq_core.metrics.grasp_matrix import grasp_matrix_from_frames, singular_value_metrics
from graspq_core.metrics.hand_configuration import (grasp_jacobian_from_svd, hand_jacobian,
                                                    inverse_condition, posture_metric)
from graspq_core.metrics.inputs import as_grasp_input
from graspq_core.metrics.wrench_space import is_flat, wrench_hull, wrenches_from_frames


@dataclass
class RawBatch:
    """Raw results of N grasps, in input order.

    values : (N, 10) float, metrics in :data:`METRIC_NAMES` order (NaN when undefined)
    closure : (N,) bool, force closure
    area : (N,) float, m^2, contact-polygon area; volume : (N,) float, 6-D hull volume of CW
    n_contacts : (N,) int
    errors : list of (index, message), grasps that could not be evaluated
    """

    values: np.ndarray
    closure: np.ndarray
    area: np.ndarray
    volume: np.ndarray
    n_contacts: np.ndarray
    errors: list = field(default_factory=list)

    @classmethod
    def empty(cls, count):
        """The batch of ``count`` grasps not evaluated yet (NaN values, no closure)."""
        return cls(np.full((count, len(METRIC_NAMES)), np.nan), np.zeros(count, dtype=bool),
                   np.full(count, np.nan), np.full(count, np.nan), np.zeros(count, dtype=int), [])

    def put(self, order, other):
        """Write ``other``'s results at rows ``order`` (indices into this batch)."""
        order = np.asarray(order, dtype=int)
        if order.size:
            self.values[order], self.closure[order], self.area[order] = (
                other.values, other.closure, other.area)
            self.volume[order], self.n_contacts[order] = other.volume, other.n_contacts
        self.errors.extend((int(order[i]), msg) for i, msg in other.errors)

    @classmethod
    def concatenate(cls, parts, offsets):
        """One batch of parts that start at ``offsets`` in the whole."""
        return cls(np.concatenate([p.values for p in parts]),
                   np.concatenate([p.closure for p in parts]),
                   np.concatenate([p.area for p in parts]),
                   np.concatenate([p.volume for p in parts]),
                   np.concatenate([p.n_contacts for p in parts]),
                   [(start + i, msg) for p, start in zip(parts, offsets) for i, msg in p.errors])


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
    by_joints: dict[int, list[int]] = {}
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


_CONTROLLER: list[Any] = []


def _single_thread_blas():
    """Context keeping BLAS to one thread: every product here is small, and BLAS threads only
    spin against each other (and against the pool's other workers), several times slower."""
    if not _CONTROLLER:
        from threadpoolctl import ThreadpoolController
        _CONTROLLER.append(ThreadpoolController())
    return _CONTROLLER[0].limit(limits=1, user_api='blas')


def raw_batch(items):
    """Check and evaluate batch items; bad items get an error message instead of values.

    Parameters
    ----------
    items : sequence of GraspInput, JSON-form dicts or keyword dicts (see
        :func:`graspq_core.metrics.inputs.as_grasp_input`)

    Returns
    -------
    RawBatch
    """
    with _single_thread_blas():
        return _raw_batch_unlimited(items)


def _raw_batch_unlimited(items):
    out = RawBatch.empty(len(items))
    values, closure, area, volume, n_contacts, errors = (
        out.values, out.closure, out.area, out.volume, out.n_contacts, out.errors)
    groups: dict[Any, list[int]] = {}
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
            group = _group_metrics([grasps[i] for i in idx])
        except (np.linalg.LinAlgError, FloatingPointError, ValueError):
            if len(idx) == 1:
                errors.append((idx[0], f'numerical failure: {sys.exc_info()[1]}'))
                continue
            # Isolate the grasp that broke the stacked evaluation.
            for i in idx:
                out.put([i], _raw_batch_unlimited([grasps[i]]))
            continue
        values[idx], closure[idx], area[idx], volume[idx] = group
    errors.sort()
    return out
