"""Clusters of tries (thesis 5.5.1-5.5.2) and their Robust / Fragile / Futile labels (thesis 5.6).

A *cluster* is the tries of one candidate under one gravity vector (object orientation) and one
object variant; a *group* is all the tries of one candidate, over variants and orientations.

Stopping rule (thesis 5.5.2: "if we get three trials with the same result we stop"; a cluster has
3 to 5 experimental grasps): tries continue until one score has been seen ``stop_equal`` times or
``max_valid`` valid tries are done. With the thesis's 3-5 this ends every cluster with exactly
three equal scores: after 3 (SSS), 4 (SSFS) or 5 (SSFFx) valid tries. Not-valid (UNKNOWN) tries
are discarded as in the thesis and a new try is made, at most ``max_attempts`` in all; a cluster
whose first ``give_up`` attempts are all Not valid (the candidate is not feasible) stops early.
"""

from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from graspq_core.errors import InputError

VALID = ('SUCCESS', 'FAIL')


@dataclass
class StopRule:
    """When a cluster has enough tries.

    min_valid, max_valid : int, valid tries per cluster (thesis: 3 and 5)
    stop_equal : int or None, stop once one score occurred this often (default ``min_valid``)
    max_attempts : int or None, tries in all, Not valid included (default ``2 * max_valid``)
    give_up : int, stop when the first ``give_up`` attempts are all Not valid
    """

    min_valid: int = 3
    max_valid: int = 5
    stop_equal: int = None
    max_attempts: int = None
    give_up: int = 3

    @classmethod
    def parse(cls, text):
        """A rule from ``'3-5'`` (min-max valid tries) or ``'3'`` (exactly that many)."""
        try:
            parts = [int(p) for p in str(text).split('-')]
        except ValueError:
            raise InputError(f'tries must look like 3-5 or 3, got {text!r}') from None
        if len(parts) == 1:
            parts = parts * 2
        if len(parts) != 2 or not 1 <= parts[0] <= parts[1]:
            raise InputError(f'tries must be MIN-MAX with 1 <= MIN <= MAX, got {text!r}')
        return cls(parts[0], parts[1]).validate()

    def validate(self):
        if not 1 <= int(self.min_valid) <= int(self.max_valid):
            raise InputError(f'need 1 <= min_valid <= max_valid, got {self.min_valid}, '
                             f'{self.max_valid}')
        return self

    @property
    def equal(self):
        return int(self.min_valid if self.stop_equal is None else self.stop_equal)

    @property
    def attempts(self):
        return int(2 * self.max_valid if self.max_attempts is None else self.max_attempts)

    def done(self, scores):
        """True when a cluster with these try scores (in order, UNKNOWN included) is complete.

        Parameters
        ----------
        scores : sequence of str, 'SUCCESS' | 'FAIL' | 'UNKNOWN'
        """
        scores = list(scores)
        valid = [s for s in scores if s in VALID]
        if len(scores) >= self.attempts:
            return True
        if len(scores) >= self.give_up and not any(s in VALID for s in scores[:self.give_up]):
            return True
        if len(valid) >= self.max_valid:
            return True
        if len(valid) >= self.min_valid and max(Counter(valid).values()) >= self.equal:
            return True
        return False


def label(scores):
    """Robust / Fragile / Futile of a set of try scores (thesis 5.6); UNKNOWN tries are ignored.

    Returns
    -------
    'ROBUST' (all SUCCESS), 'FUTILE' (all FAIL), 'FRAGILE' (both) or '' (no valid try)
    """
    valid = {s for s in scores if s in VALID}
    if not valid:
        return ''
    if valid == {'SUCCESS'}:
        return 'ROBUST'
    if valid == {'FAIL'}:
        return 'FUTILE'
    return 'FRAGILE'


def majority(scores):
    """Most frequent valid score; a tie (possible only when a cluster ran out of attempts) counts
    as 'FAIL', since the grasp did not hold reliably; 'UNKNOWN' when there is no valid try."""
    counts = Counter(s for s in scores if s in VALID)
    if not counts:
        return 'UNKNOWN'
    if counts['SUCCESS'] > counts['FAIL']:
        return 'SUCCESS'
    return 'FAIL'


@dataclass
class ClusterSummary:
    """A cluster's average grasp (thesis 5.5.1): mean metrics and majority score of its tries.

    cluster_id, group_id, candidate_id : str
    n_tries, n_valid : int
    scores : list of str, in try order
    score : majority score; label : cluster label
    metrics : dict name -> mean over valid tries (NaN-aware; NaN when none)
    gravity : (3,) float, mean gravity vector of the tries (object frame)
    """

    cluster_id: str
    group_id: str
    candidate_id: str
    n_tries: int
    n_valid: int
    scores: list
    score: str
    label: str
    metrics: dict = field(default_factory=dict)
    gravity: np.ndarray = None


def summarize(records):
    """The :class:`ClusterSummary` of one cluster's ExperimentalGrasp records."""
    if not records:
        raise InputError('a cluster needs at least one try')
    first = records[0]
    scores = [r.score for r in records]
    valid = [r for r in records if r.score in VALID]
    names = sorted({name for r in records for name in r.metrics})
    metrics = {}
    for name in names:
        values = np.array([r.metrics.get(name, np.nan) for r in valid], dtype=float)
        finite = values[np.isfinite(values)]
        metrics[name] = float(finite.mean()) if len(finite) else float('nan')
    gravity = np.mean([np.asarray(r.gravity, float) for r in records], axis=0)
    return ClusterSummary(first.cluster_id, first.group_id, first.candidate_id, len(records),
                          len(valid), scores, majority(scores), label(scores), metrics, gravity)


def group_labels(records):
    """dict group_id -> label over all the group's tries (weights and gravity vectors)."""
    by_group = {}
    for r in records:
        by_group.setdefault(r.group_id, []).append(r.score)
    return {g: label(s) for g, s in by_group.items()}


def run_cluster(run_one, rule):
    """Run tries until ``rule`` says the cluster is complete.

    Parameters
    ----------
    run_one : callable(try_index) -> protocol.TryResult (or anything with ``.record.score``)
    rule : StopRule

    Returns
    -------
    list of TryResult; a cancelled try ends the cluster
    """
    results = []
    while not rule.done([r.record.score for r in results]):
        result = run_one(len(results))
        results.append(result)
        if getattr(result, 'cancelled', False):
            break
    return results
