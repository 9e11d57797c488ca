"""Clusters of tries (thesis 5.5.1-5.5.2): when a cluster has enough tries, and running them.

A *cluster* is the tries of one candidate under one gravity vector (object orientation) and one
object variant; a *group* is all the tries of one candidate, over variants and orientations.
Their ids and labels are :mod:`graspq_core.constants` and :mod:`graspq_core.labels`.

Stopping rule (thesis 5.5.2: "if we get three trials with the same result we stop"; a cluster has
3 to 5 experimental grasps): tries continue until one score has been seen ``stop_equal`` times or
``max_valid`` valid tries are done. With the thesis's 3-5 this ends every cluster with exactly
three equal scores: after 3 (SSS), 4 (SSFS) or 5 (SSFFx) valid tries. Not-valid (UNKNOWN) tries
are discarded as in the thesis and a new try is made, at most ``max_attempts`` in all; a cluster
whose first ``give_up`` attempts are all Not valid (the candidate is not feasible) stops early.
"""

from collections import Counter
from dataclasses import dataclass
from typing import Any

from graspq_core.constants import VALID_SCORES as VALID
from graspq_core.errors import InputError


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
    stop_equal: int | None = None
    max_attempts: int | None = None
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
    results: list[Any] = []
    while not rule.done([r.record.score for r in results]):
        result = run_one(len(results))
        results.append(result)
        if getattr(result, 'cancelled', False):
            break
    return results
