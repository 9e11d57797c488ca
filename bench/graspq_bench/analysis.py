"""``graspq bench analysis``: how long the thesis-sized analyses take on this machine.

Stages: summary statistics and both correlation matrices of a synthetic 882,000-row table (the
size of thesis 4.2), distribution fits of one metric (20,000-value subsample, as the command
does), and the closures of the sensitivity driver (bottle, Barrett, one process), from which the
thesis-sized sensitivity run (882,000 variations, 4.3) is extrapolated over all cores.
"""

import json
import os
import sys
import time

import numpy as np
import pandas as pd

from graspq_core.analysis.correlation import correlation_matrices
from graspq_core.analysis.dataset import METRIC_NAMES
from graspq_core.analysis.distributions import fit_distributions
from graspq_core.analysis.variability import summary_statistics

THESIS_GRASPS = 882_000
THESIS_VARIATIONS = 882_000


def _table(n, seed=0):
    rng = np.random.default_rng(seed)
    data = rng.gamma(2.0, 0.2, (n, len(METRIC_NAMES)))
    data[:, 2] = np.sqrt(data[:, 0])
    return pd.DataFrame(data, columns=list(METRIC_NAMES))


def _timed(func, *args, **kwargs):
    start = time.perf_counter()
    func(*args, **kwargs)
    return time.perf_counter() - start


def _closure_rate(budget):
    """Seconds per closure (bottle, Barrett), or None without the closure pipeline."""
    try:
        from graspq_core.analysis.perturbation import perturb_pose
        from graspq_core.analysis.sensitivity import _with_pose
        from graspq_core.candidates import CandidateParams, generate_candidates
        from graspq_core.closure import close_candidate
        from graspq_core.hands import load_hand
        from graspq_core.objects import load_object
    except ImportError:
        return None, 0
    obj, hand = load_object('bottle'), load_hand('barrett')
    cand = generate_candidates(obj, hand, CandidateParams(sampler='thesis', max_candidates=5),
                               seed=0)[0]
    close_candidate(obj, hand, cand)   # loads the bodies: not part of the rate
    poses, _ = perturb_pose(cand.pose, 1000, seed=0)
    count, start = 0, time.perf_counter()
    while time.perf_counter() - start < budget and count < len(poses):
        close_candidate(obj, hand, _with_pose(cand, poses[count], f'v{count}'))
        count += 1
    return (time.perf_counter() - start) / max(count, 1), count


def run(args):
    budget = args.seconds or 5.0
    frame = _table(THESIS_GRASPS)
    figures = {'rows': THESIS_GRASPS,
               'statistics_s': _timed(summary_statistics, frame),
               'correlation_s': _timed(correlation_matrices, frame),
               'fits_one_metric_s': _timed(fit_distributions, frame['QA1'].to_numpy())}
    per_closure, count = _closure_rate(budget)
    cores = os.cpu_count() or 1
    figures.update(closure_s=per_closure, closures_timed=count, cores=cores)
    if per_closure is not None:
        # one process measured; the cores figure divides it (linear scaling assumed)
        figures['thesis_sensitivity_h_one_process'] = THESIS_VARIATIONS * per_closure / 3600
        figures['thesis_sensitivity_h_projected'] = THESIS_VARIATIONS * per_closure / cores / 3600
    figures.update({
        'load_average_1min': os.getloadavg()[0],
        'includes': 'the analysis functions on a synthetic table of the thesis size; closures of '
                    'perturbed poses in one process (the first closing, world creation, untimed)',
        'leaves_out': 'reading the campaign tables and writing the report; the cores figure of '
                      'the sensitivity is projected, not measured'})
    if args.json:
        print(json.dumps(figures))
    else:
        print(f'{THESIS_GRASPS} grasps: statistics {figures["statistics_s"]:.2f} s, correlation '
              f'{figures["correlation_s"]:.2f} s, fits {figures["fits_one_metric_s"]:.2f} s per '
              f'metric (x10 for the command)')
        if per_closure is None:
            print('closure pipeline unavailable: no sensitivity figure', file=sys.stderr)
        else:
            print(f'sensitivity: {1e3 * per_closure:.1f} ms per closure ({count} timed, one '
                  f'process); thesis-sized run ({THESIS_VARIATIONS} variations): '
                  f'{figures["thesis_sensitivity_h_one_process"]:.1f} h in one process, projected '
                  f'to {cores} cores (not measured) '
                  f'{figures["thesis_sensitivity_h_projected"]:.1f} h')
        print(f'1-min load {figures["load_average_1min"]:.1f}; includes: {figures["includes"]}; '
              f'leaves out: {figures["leaves_out"]}')
    return 0
