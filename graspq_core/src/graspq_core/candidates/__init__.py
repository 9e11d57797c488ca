"""Grasp candidates: hand base poses in the object frame with a preshape, from one of two samplers.

``table`` (:mod:`.table`; the default of the ranking, ``graspq execute`` / ``campaign``, grasp
tables and benchmarks)
    for an object resting on a support: approaches from above and the sides, the hand above the
    support by construction, the pre-grasp sized to the object (:mod:`.pregrasp`) and turned to
    its principal axes.
``thesis`` (:mod:`.thesis`)
    the thesis's approach rays (section 3.4, Table 4.2) and random sampling, for the thesis's
    analyses and datasets.

:func:`generate_candidates` dispatches on ``CandidateParams.sampler``; a candidate is a
:class:`Candidate` (docs/contracts.md).
"""

from dataclasses import replace
from typing import TYPE_CHECKING, Any

from graspq_core.candidates import table, thesis
from graspq_core.candidates.params import (METHODS, SAMPLERS, TABLE_STANDOFFS, THESIS_STANDOFFS,
                                           Candidate, CandidateParams)
from graspq_core.candidates.rays import (MESH_LOCK, LockedRays, box_rays, cast_rays,
                                         grid_offsets, thread_safe_rays)
from graspq_core.candidates.thesis import hand_poses

if TYPE_CHECKING:
    from graspq_core.objects.model import ObjectModel

__all__ = ['METHODS', 'MESH_LOCK', 'SAMPLERS', 'TABLE_STANDOFFS', 'THESIS_STANDOFFS', 'Candidate',
           'CandidateParams', 'LockedRays', 'box_rays', 'cast_rays', 'generate_candidates',
           'grid_offsets', 'hand_poses', 'resting_on', 'thread_safe_rays']


def resting_on(params: CandidateParams, obj: 'ObjectModel',
               orientation_id: int | None) -> CandidateParams:
    """``params`` for the object resting in stable pose ``orientation_id``: ``up`` set to the
    support's normal in the object frame (rounded to 1e-9, so that tables and ids do not depend
    on the last bits of a pose), unless given or ``orientation_id`` is None."""
    import numpy as np
    if orientation_id is None or params.up is not None:
        return params
    rest = np.asarray(obj.stable_poses()[int(orientation_id)][0], float)
    up = tuple(float(v) for v in np.round(rest[:3, :3].T @ np.array([0.0, 0.0, 1.0]), 9))
    return replace(params, up=up)


def generate_candidates(obj: 'ObjectModel', hand: Any, params: CandidateParams | None = None,
                        seed: int = 0) -> list[Candidate]:
    """Grasp candidates for an object and a hand, from the sampler ``params.sampler`` names.

    Parameters
    ----------
    obj : graspq_core.objects.ObjectModel
    hand : HandModel (the thesis sampler takes anything with ``name``, ``preshapes`` and
        ``palm_offset``)
    params : CandidateParams or None (the table sampler's defaults)
    seed : int, the same seed gives the same candidates with the same ids

    Returns
    -------
    list of Candidate, in ascending id order
    """
    params = (params or CandidateParams()).validate()
    sampler = table.generate if params.sampler == 'table' else thesis.generate
    return sampler(obj, hand, params, seed=int(seed))
