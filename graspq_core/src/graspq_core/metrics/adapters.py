"""From a grasp (contacts, joints, hand, object) to its metrics: the one entry with one error
policy.

The static closure, step 5 of the lift protocol, the ranking pipeline and relabelling all
evaluate grasps through :func:`evaluate_contacts`. The object gives the reference point p (its
bounding-box centre) and the torque scale rho (``distance_max``); the hand gives the per-hand
constants of QB2 / QC2 and its friction coefficient (:attr:`HandModel.friction`, the thesis's
mu = 0.4 unless its hand.yaml says otherwise).

Error policy: a grasp that cannot be evaluated (no contact, a degenerate contact set, a
numerical failure) never raises here. Its :class:`~graspq_core.metrics.MetricResult` has every
value NaN and ``error`` saying why, so batches go on and callers decide.
"""

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from graspq_core.constants import CONE_EDGES, METRIC_NAMES
from graspq_core.errors import InputError
from graspq_core.metrics.evaluate import MetricResult, evaluate_grasp
from graspq_core.types import Contact, Joint

if TYPE_CHECKING:
    from graspq_core.hands.model import HandModel
    from graspq_core.metrics.normalization import Normalizer
    from graspq_core.objects.model import ObjectModel


def failed_result(message: str, n_contacts: int = 0) -> MetricResult:
    """The all-NaN :class:`MetricResult` of a grasp that could not be evaluated."""
    n = len(METRIC_NAMES)
    return MetricResult(np.full(n, np.nan), np.full(n, np.nan), np.full(n, -1, dtype=int),
                        False, math.nan, math.nan, int(n_contacts), message)


def evaluate_contacts(obj: 'ObjectModel', hand: 'HandModel', contacts: Sequence[Contact],
                      joints: Sequence[Joint] | None = None, friction: float | None = None,
                      cone_edges: int = CONE_EDGES,
                      normalizer: 'Normalizer | None' = None) -> MetricResult:
    """The ten metrics of a grasp given by its contacts and joints.

    Parameters
    ----------
    obj : ObjectModel (``center`` (3,) m, ``distance_max`` m), the frame of the contacts
    hand : HandModel (``area_max``, ``volume_max``, ``friction``)
    contacts : list of types.Contact, object frame (normals into the object)
    joints : list of types.Joint or None, object frame; None leaves QD1 / QD2 undefined
    friction : float or None, Coulomb mu (None: the hand's)
    cone_edges : int, edges per linearised friction cone
    normalizer : Normalizer or None (the thesis thresholds)

    Returns
    -------
    MetricResult; ``error`` is set (and every value NaN) when the grasp cannot be evaluated
    """
    if not contacts:
        return failed_result('no contacts')
    mu = hand.friction if friction is None else float(friction)
    try:
        return evaluate_grasp(np.array([c.point for c in contacts], dtype=float),
                              np.array([c.normal for c in contacts], dtype=float),
                              np.asarray(obj.center, dtype=float), float(obj.distance_max),
                              joints=joints or None,
                              contact_joints=([tuple(c.joints) for c in contacts]
                                              if joints else None),
                              area_max=hand.area_max, volume_max=hand.volume_max, friction=mu,
                              cone_edges=cone_edges, normalizer=normalizer)
    except InputError as exc:
        return failed_result(str(exc), len(contacts))
