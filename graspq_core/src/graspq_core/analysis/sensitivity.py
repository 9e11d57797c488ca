"""Sensitivity of the metrics to errors in the hand pose (thesis 4.3, 6.2 Table 6.8).

For reference grasp ``j`` with metric value ``x_0`` and valid variations ``x_1..x_nv``:

* ``sigma_j = sqrt(mean_i (x_i - x_0)^2)`` (``form='rms'``, the default). The thesis prints
  ``(1/n_v) sqrt(sum_i (x_i - x_0)^2)``, which shrinks like ``1/sqrt(n_v)`` and could not level off
  from 50 variations on as its Fig. 4.11 shows; ``form='literal'`` computes the printed formula.
* ``SI`` of an object = mean of ``sigma_j`` over its references; ``GSI`` = mean of ``SI`` over the
  objects; ``GSI_N = 100 * GSI / (T_max - T_min)`` with the percentile (P10 / P90) thresholds.

A reference is *good* for a metric when ``x_0 >= P50`` (the median of the variability data, or of
the references when no median is given), *bad* otherwise. A variation *improves* when
``x_i > x_0`` and *worsens* when ``x_i < x_0`` (all ten metrics grow with quality); the splits
recompute ``sigma_j`` over that subset of variations only, leaving out references without any.
Non-finite values are left out per metric.
"""

import copy
import dataclasses
from typing import Any

import numpy as np
import pandas as pd

from graspq_core.analysis.perturbation import SIGMA_ROTATION, SIGMA_TRANSLATION, perturb_pose
from graspq_core.constants import METRIC_NAMES
from graspq_core.engine import make_engine
from graspq_core.engine import progress as progress_bar
from graspq_core.errors import InputError

REFERENCE_GROUPS = ('good', 'bad', 'all')
VARIATION_GROUPS = ('all', 'improve', 'worsen')
DISCARD_REASONS = ('in_collision', 'no_contact', 'not_force_closure', 'no_metrics')


@dataclasses.dataclass
class SensitivityResult:
    """Sensitivity statistics of one set of reference grasps.

    Attributes
    ----------
    metric_names : tuple of str, (m,)
    sigma : (n_ref, m) float
        ``sigma_j`` per reference and metric (NaN where undefined).
    si : pandas.DataFrame, (n_objects, m)
        SI per object.
    gsi : pandas.Series, (m,)
        GSI, in the metric's units.
    gsi_n : pandas.Series, (m,)
        GSI_N, percent.
    split : pandas.DataFrame
        GSI_N (percent) per ``(reference group, variation group)`` row, one column per metric.
    counts : pandas.DataFrame
        Per ``(reference group, kind)`` row, one column per metric: number of ``references`` and of
        ``variations``, ``improve``, ``worsen``, ``unchanged`` variations.
    n_variations, n_valid, n_discarded : int
        Variations generated, kept and discarded (over all references).
    """

    metric_names: tuple
    sigma: np.ndarray
    si: pd.DataFrame
    gsi: pd.Series
    gsi_n: pd.Series
    split: pd.DataFrame
    counts: pd.DataFrame
    n_variations: int = 0
    n_valid: int = 0
    n_discarded: int = 0


def _sigma(deltas, form):
    """sigma_j of one reference from the (k,) finite differences x_i - x_0."""
    if len(deltas) == 0:
        return np.nan
    if form == 'rms':
        return float(np.sqrt(np.mean(deltas ** 2)))
    return float(np.sqrt(np.sum(deltas ** 2)) / len(deltas))


def _gsi(sigma, object_ids):
    """GSI per metric: mean over objects of the mean over their references (NaN-aware)."""
    frame = pd.DataFrame(sigma)
    frame['object'] = object_ids
    si = frame.groupby('object', sort=True).mean()
    return si, si.mean(axis=0, skipna=True)


def sensitivity_indices(reference_values, variation_values, thresholds, metric_names=None,
                        object_ids=None, medians=None, valid=None, form='rms'):
    """SI, GSI and GSI_N per metric with the good/bad and improve/worsen splits.

    Parameters
    ----------
    reference_values : (n_ref, m) float
        Metric values of the reference grasps.
    variation_values : list of n_ref arrays, each (n_v_j, m) float
        Metric values of each reference's variations (``n_v_j`` may differ and may be 0).
    thresholds : dict name -> (T_min, T_max)
        Normalisation range per metric (the thesis uses P10 / P90 of the variability data).
    metric_names : sequence of str or None
        Names of the m columns; default ``METRIC_NAMES`` (m must then be 10).
    object_ids : (n_ref,) labels or None
        Object of each reference; SI is averaged per object first. Default: one object.
    medians : dict name -> float or None
        P50 per metric splitting good from bad references; default the median of the references.
    valid : list of n_ref (n_v_j,) bool arrays or None
        Which variations count (the others were discarded: collision, no force closure).
    form : {'rms', 'literal'}
        See the module docstring.

    Returns
    -------
    SensitivityResult
    """
    if form not in ('rms', 'literal'):
        raise InputError(f"sigma form must be 'rms' or 'literal', got {form!r}")
    ref = np.asarray(reference_values, dtype=float)
    if ref.ndim != 2:
        raise InputError(f'reference values must be (n_ref, m), got shape {ref.shape}')
    n_ref, m = ref.shape
    names = tuple(metric_names) if metric_names is not None else METRIC_NAMES
    if len(names) != m:
        raise InputError(f'{len(names)} metric names for {m} metric columns')
    variations, n_total = _kept_variations(variation_values, valid, n_ref, m)
    objects = np.asarray(object_ids if object_ids is not None else ['all'] * n_ref, dtype=object)
    if objects.shape != (n_ref,):
        raise InputError(f'{len(objects)} object ids for {n_ref} references')
    missing = [name for name in names if name not in thresholds]
    if missing:
        raise InputError(f'no threshold for metric(s) {", ".join(missing)}')
    span = np.array([thresholds[name][1] - thresholds[name][0] for name in names], dtype=float)
    span[span == 0] = np.nan
    if medians is None:
        with np.errstate(all='ignore'):
            p50 = np.array([np.nanmedian(ref[:, k]) if np.isfinite(ref[:, k]).any() else np.nan
                            for k in range(m)])
    else:
        p50 = np.array([medians.get(name, np.nan) for name in names], dtype=float)
    sig, n_kind = _sigmas(ref, variations, form)
    good = ref >= p50[None, :]
    defined = np.isfinite(ref) & np.isfinite(p50)[None, :]
    ref_masks = {'good': good & defined, 'bad': ~good & defined, 'all': np.isfinite(ref)}
    si, gsi = _gsi(sig[0], objects)
    si.columns = list(names)
    gsi.index = list(names)
    gsi_n = 100.0 * gsi / span
    split, counts = _split_tables(sig, n_kind, ref_masks, objects, span, names)
    n_valid = sum(len(v) for v in variations)
    return SensitivityResult(names, sig[0], si, pd.Series(gsi.to_numpy(), index=list(names)),
                             pd.Series(gsi_n.to_numpy(), index=list(names)), split, counts,
                             n_total, n_valid, n_total - n_valid)


def _kept_variations(variation_values, valid, n_ref, m):
    """The variations that count, per reference ((n_v_j, m) each), and how many there were."""
    if len(variation_values) != n_ref:
        raise InputError(f'{len(variation_values)} variation arrays for {n_ref} references')
    variations, n_total = [], 0
    for j, values in enumerate(variation_values):
        values = np.asarray(values, dtype=float).reshape(-1, m)
        n_total += len(values)
        if valid is not None:
            mask = np.asarray(valid[j], dtype=bool)
            if mask.shape != (len(values),):
                raise InputError(f'valid mask {j} has shape {mask.shape}, expected '
                                 f'({len(values)},)')
            values = values[mask]
        variations.append(values)
    return variations, n_total


def _sigmas(ref, variations, form):
    """sigma per (variation group, reference, metric) and the counts of variations per kind.

    Returns
    -------
    sig : (3, n_ref, m) float, for the :data:`VARIATION_GROUPS` all / improve / worsen
    n_kind : (4, n_ref, m) int, variations, improve, worsen, unchanged
    """
    n_ref, m = ref.shape
    sig = np.full((len(VARIATION_GROUPS), n_ref, m), np.nan)
    n_kind = np.zeros((4, n_ref, m), dtype=int)
    for j in range(n_ref):
        for k in range(m):
            x0 = ref[j, k]
            if not np.isfinite(x0):
                continue
            x = variations[j][:, k]
            d = x[np.isfinite(x)] - x0
            for g, subset in enumerate((d, d[d > 0], d[d < 0])):
                sig[g, j, k] = _sigma(subset, form)
            n_kind[:, j, k] = (len(d), np.sum(d > 0), np.sum(d < 0), np.sum(d == 0))
    return sig, n_kind


def _split_tables(sig, n_kind, ref_masks, objects, span, names):
    """GSI_N per (reference group, variation group) and the counts per (reference group, kind)."""
    rows, count_rows = {}, {}
    for rg in REFERENCE_GROUPS:
        mask = ref_masks[rg]
        for g, vg in enumerate(VARIATION_GROUPS):
            _, value = _gsi(np.where(mask, sig[g], np.nan), objects)
            rows[(rg, vg)] = 100.0 * value.to_numpy() / span
        count_rows[(rg, 'references')] = mask.sum(axis=0)
        for i, kind in enumerate(('variations', 'improve', 'worsen', 'unchanged')):
            count_rows[(rg, kind)] = np.where(mask, n_kind[i], 0).sum(axis=0)
    split = pd.DataFrame.from_dict(rows, orient='index', columns=list(names))
    split.index = pd.MultiIndex.from_tuples(split.index, names=['reference', 'variations'])
    counts = pd.DataFrame.from_dict(count_rows, orient='index', columns=list(names))
    counts.index = pd.MultiIndex.from_tuples(counts.index, names=['reference', 'kind'])
    return split, counts


@dataclasses.dataclass
class SensitivityRun:
    """The closed reference grasps and their variations from :func:`run_sensitivity`.

    Attributes
    ----------
    metric_names : tuple of str, (m,)
    reference_ids, object_ids, hands : lists of str, (n_ref,), references that closed
    reference_values : (n_ref, m) float, raw metrics
    variation_values : list of (n_v_j, m) float, raw metrics of the kept variations
    distances : list of (n_v_j,) float, metres, distance of each kept variation to its reference
    n_generated : (n_ref,) int, variations generated per reference
    discarded : dict reason -> int, variations left out (``DISCARD_REASONS``)
    skipped_references : dict reason -> int, references that did not close in force closure
    """

    metric_names: tuple
    reference_ids: list
    object_ids: list
    hands: list
    reference_values: np.ndarray
    variation_values: list
    distances: list
    n_generated: np.ndarray
    discarded: dict
    skipped_references: dict

    def indices(self, thresholds, medians=None, form='rms', by_object=True):
        """:func:`sensitivity_indices` of this run (counts of discarded variations included)."""
        result = sensitivity_indices(self.reference_values, self.variation_values, thresholds,
                                     self.metric_names,
                                     self.object_ids if by_object else None, medians, form=form)
        result.n_variations = int(np.sum(self.n_generated))
        result.n_discarded = int(sum(self.discarded.values()))
        result.n_valid = result.n_variations - result.n_discarded
        return result

    def changes(self):
        """Per metric, the metric change of every kept variation and its distance.

        Returns
        -------
        distances : (N,) float, metres
        deltas : (N, m) float, ``x_i - x_0``
        hands : (N,) object, hand of each variation's reference
        """
        parts = [(d, v - self.reference_values[j][None, :], [self.hands[j]] * len(d))
                 for j, (d, v) in enumerate(zip(self.distances, self.variation_values))]
        if not parts:
            m = len(self.metric_names)
            return np.zeros(0), np.zeros((0, m)), np.zeros(0, dtype=object)
        return (np.concatenate([p[0] for p in parts]),
                np.concatenate([p[1] for p in parts], axis=0).reshape(-1, len(self.metric_names)),
                np.array([h for p in parts for h in p[2]], dtype=object))

    @classmethod
    def concatenate(cls, runs):
        """Join runs (e.g. one per object or hand) into one."""
        runs = list(runs)
        if not runs:
            raise InputError('no sensitivity runs to join')
        names = runs[0].metric_names
        m = len(names)
        return cls(names, sum((r.reference_ids for r in runs), []),
                   sum((r.object_ids for r in runs), []), sum((r.hands for r in runs), []),
                   np.concatenate([r.reference_values.reshape(-1, m) for r in runs], axis=0),
                   sum((r.variation_values for r in runs), []),
                   sum((r.distances for r in runs), []),
                   np.concatenate([r.n_generated for r in runs]),
                   {k: sum(r.discarded.get(k, 0) for r in runs) for k in DISCARD_REASONS},
                   {k: sum(r.skipped_references.get(k, 0) for r in runs)
                    for k in DISCARD_REASONS})


def _with_pose(candidate: Any, pose: Any, suffix: str) -> Any:
    """A copy of a candidate with another hand pose (and an id that says it is a variation)."""
    # a flag, not the call in the if: the call would narrow candidate to a bare DataclassInstance
    is_dc = dataclasses.is_dataclass(candidate)
    if is_dc:
        names = {f.name for f in dataclasses.fields(candidate)}
        changes = {'pose': pose}
        if 'id' in names:
            changes['id'] = f'{candidate.id}/{suffix}'
        return dataclasses.replace(candidate, **changes)
    other = copy.copy(candidate)
    other.pose = pose
    if hasattr(other, 'id'):
        other.id = f'{candidate.id}/{suffix}'
    return other


def _outcome(result, metric_names, require_force_closure):
    """(reason or None, (m,) raw metric values) of one closure result."""
    status = getattr(result, 'status', None)
    if status in ('in_collision', 'no_contact'):
        return status, None
    if status != 'ok' or getattr(result, 'metrics', None) is None:
        return 'no_metrics', None
    metrics = result.metrics
    if require_force_closure and not bool(getattr(metrics, 'force_closure', False)):
        return 'not_force_closure', None
    raw = metrics.raw
    return None, np.array([raw.get(name, np.nan) for name in metric_names], dtype=float)


@dataclasses.dataclass
class ReferenceOutcome:
    """One reference grasp closed with its variations (picklable across processes).

    reason : None when the reference closed (in force closure when required), else why not
        (one of :data:`DISCARD_REASONS`), or 'surplus' (closed after enough references were found)
    x0 : (m,) float or None, its raw metrics
    values : (k, m) float or None, raw metrics of the kept variations
    distances : (k,) float or None, m, of the kept variations to the reference
    n_generated : int, variations generated
    discarded : dict reason -> int, variations left out
    """

    reason: str | None = None
    x0: np.ndarray | None = None
    values: np.ndarray | None = None
    distances: np.ndarray | None = None
    n_generated: int = 0
    discarded: dict = dataclasses.field(default_factory=lambda: dict.fromkeys(DISCARD_REASONS, 0))


def _reference_task(task):
    """Close one reference and its variations (``task``: the tuple built by
    :func:`run_sensitivity`); returns a :class:`ReferenceOutcome`."""
    (obj, hand, candidate, index, n, seed, close, sigma_translation, sigma_rotation,
     metric_names, require_force_closure) = task
    outcome = ReferenceOutcome()
    outcome.reason, outcome.x0 = _outcome(close(obj, hand, candidate), metric_names,
                                          require_force_closure)
    if outcome.reason is not None:
        return outcome
    rng = np.random.default_rng([seed, index])
    poses, distances = perturb_pose(candidate.pose, n, sigma_translation, sigma_rotation, rng)
    values, kept = [], []
    for i, pose in enumerate(poses):
        why, x = _outcome(close(obj, hand, _with_pose(candidate, pose, f'v{i}')), metric_names,
                          require_force_closure)
        if why is None:
            values.append(x)
            kept.append(distances[i])
        else:
            outcome.discarded[why] += 1
    outcome.values = np.array(values, dtype=float).reshape(-1, len(metric_names))
    outcome.distances = np.array(kept, dtype=float)
    outcome.n_generated = n
    return outcome


def run_sensitivity(obj, hand, references, n=50, seed=0, close=None,
                    sigma_translation=SIGMA_TRANSLATION, sigma_rotation=SIGMA_ROTATION,
                    metric_names=METRIC_NAMES, require_force_closure=True, max_references=None,
                    jobs=1, progress=True, engine=None, address=None):
    """Close reference grasps and ``n`` pose variations of each (thesis 4.3.1).

    Parameters
    ----------
    obj : objects.ObjectModel (or anything ``close`` accepts)
    hand : hands model (or anything ``close`` accepts)
    references : sequence of candidates
        Each has ``pose`` (types.Pose of the hand base frame) and ``id``; variations are copies
        with a perturbed pose and id ``<id>/v<i>``.
    n : int
        Variations per reference.
    seed : int
        Variations of reference ``j`` use ``numpy.random.default_rng([seed, j])``, so results do
        not depend on ``jobs``.
    close : callable ``close(obj, hand, candidate) -> result``
        With ``result.status`` (``'ok' | 'in_collision' | 'no_contact'``) and ``result.metrics``
        (``.raw`` dict name -> float, ``.force_closure`` bool), as
        :func:`graspq_core.closure.close_candidate`. Must be picklable when ``jobs > 1``.
    sigma_translation, sigma_rotation : float
        See :func:`graspq_core.analysis.perturbation.perturb_pose`.
    metric_names : sequence of str
    require_force_closure : bool
        Keep only references and variations in force closure (the thesis's rule).
    max_references : int or None
        Stop after this many references closed in force closure, taking them in the given order
        (pass a shuffled candidate list to draw references at random); None uses them all.
    jobs : int or None
        Worker processes (None: all cores); 1 runs in this process.
    progress : bool
        Show a progress bar on stderr.
    engine, address
        The engine (:func:`graspq_core.engine.make_engine`; default local). Object, hand and
        ``close`` go to each worker once; a task is one reference and its variations.

    Returns
    -------
    SensitivityRun
        References that did not close in force closure are left out and counted in
        ``skipped_references``; candidates after the last reference needed are not counted.
    """
    if close is None or not callable(close):
        raise InputError('run_sensitivity needs a closure function close(obj, hand, candidate)')
    if int(n) != n or n < 1:
        raise InputError(f'number of variations must be a positive integer, got {n}')
    references = list(references)
    names = tuple(metric_names)
    shared = (obj, hand, int(n), seed, close, sigma_translation, sigma_rotation, names,
              require_force_closure)
    tasks = list(enumerate(references))
    outcomes = _close_references(tasks, jobs, max_references, progress, shared, engine, address)
    return _assemble_run(obj, hand, references, outcomes, names)


_SHARED: dict[str, Any] = {}


def _init_shared(shared):
    """Engine initializer: what every reference task of a run shares (object, hand, close...)."""
    _SHARED['run'] = shared


def _shared_reference_task(item):
    """:func:`_reference_task` of one ``(index, candidate)`` with the worker's shared part."""
    obj, hand, n, seed, close, sigma_t, sigma_r, names, require_fc = _SHARED['run']
    index, candidate = item
    return _reference_task((obj, hand, candidate, index, n, seed, close, sigma_t, sigma_r, names,
                            require_fc))


def _close_references(tasks, jobs, max_references, progress, shared, engine=None, address=None):
    """The :class:`ReferenceOutcome` of every task, in order, until ``max_references`` closed.

    A reference that fails costs one closure, one that holds 1 + n: batches of about as many
    tasks as are still needed are submitted, so at most one batch of surplus references is
    closed; those are marked 'surplus'.
    """
    wanted = len(tasks) if max_references is None else int(max_references)
    outcomes, found, start = [], 0, 0
    with make_engine(engine, jobs, address, _init_shared, (shared,)) as pool, \
            progress_bar(min(wanted, len(tasks)), 'sensitivity', 'ref', progress) as bar:
        # a Ray engine learns its number of workers (the cluster's CPUs) when it starts
        parallel = (pool.name == 'ray' or pool.jobs > 1) and len(tasks) > 1
        while start < len(tasks) and found < wanted:
            size = max(2 * (pool.jobs or 1), wanted - found) if parallel else 1
            batch = tasks[start:start + size]
            start += len(batch)
            for outcome in pool.map(_shared_reference_task, batch):
                if found == wanted:
                    outcome.reason = 'surplus'
                elif outcome.reason is None:
                    found += 1
                    if max_references is not None:
                        bar.update(1)
                if max_references is None:   # the bar counts candidates, not references
                    bar.update(1)
                outcomes.append(outcome)
    return outcomes


def _assemble_run(obj, hand, references, outcomes, names):
    """The :class:`SensitivityRun` of the references that closed."""
    run = SensitivityRun(names, [], [], [], np.zeros((0, len(names))), [], [],
                         np.zeros(0, dtype=int), dict.fromkeys(DISCARD_REASONS, 0),
                         dict.fromkeys(DISCARD_REASONS, 0))
    hand_name = getattr(hand, 'name', str(hand))
    object_name = getattr(obj, 'id', str(obj))
    x0s, generated = [], []
    for cand, outcome in zip(references, outcomes):
        if outcome.reason == 'surplus':
            continue
        if outcome.reason is not None:
            run.skipped_references[outcome.reason] += 1
            continue
        run.reference_ids.append(str(getattr(cand, 'id', len(run.reference_ids))))
        run.object_ids.append(str(getattr(cand, 'object_id', object_name)))
        run.hands.append(str(getattr(cand, 'hand', hand_name)))
        x0s.append(outcome.x0)
        run.variation_values.append(outcome.values)
        run.distances.append(outcome.distances)
        generated.append(outcome.n_generated)
        for key, count in outcome.discarded.items():
            run.discarded[key] += count
    run.reference_values = np.array(x0s, dtype=float).reshape(-1, len(names))
    run.n_generated = np.array(generated, dtype=int)
    return run


def gsi_n_by_group(run, thresholds, by='hand', medians=None, form='rms'):
    """GSI_N per metric for each hand (or object) of a run (thesis Table 6.8).

    Parameters
    ----------
    run : SensitivityRun
    thresholds : dict name -> (T_min, T_max)
    by : {'hand', 'object'}

    Returns
    -------
    pandas.DataFrame, (n_groups, m), percent
    """
    labels = np.asarray(run.hands if by == 'hand' else run.object_ids, dtype=object)
    rows = {}
    for group in sorted(set(labels)):
        idx = np.flatnonzero(labels == group)
        result = sensitivity_indices(run.reference_values[idx],
                                     [run.variation_values[i] for i in idx], thresholds,
                                     run.metric_names, [run.object_ids[i] for i in idx], medians,
                                     form=form)
        rows[group] = result.gsi_n
    table = pd.DataFrame(rows).T
    table.index.name = by
    return table

