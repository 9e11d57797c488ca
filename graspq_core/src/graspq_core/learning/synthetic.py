"""SYNTHETIC try tables for tests and demos: never real results.

:func:`synthetic_campaign` draws a ``tries.csv``-shaped table (docs/contracts.md, "Dataset tables")
whose relation between metrics and success is a known noisy rule, so that the learning code can be
tested without running the physics campaign. Every table it makes has ``reason`` values prefixed
``synthetic`` and :func:`write_synthetic_campaign` writes a ``SYNTHETIC`` marker file beside the
CSV; ``graspq train`` copies that flag into the model card.

The rule, per candidate grasp c with candidate metrics m_c (normalised by the thesis's P10, P90)::

    z_c     = 0.35 QA1_n + 0.35 QD1_n + 0.1 QB1_n + 0.1 QC2_n + 0.1 QB3_n      (latent quality)
    logit   = sharpness * (z_c - 0.45) - 2 (mass - 0.45) + gravity_effect * (g . u_c) + e_try
    success ~ Bernoulli(sigmoid(logit))

with u_c a random unit vector per candidate (gravity matters, as in thesis 5.6) and
e_try ~ N(0, 0.5).
The experimental grasp's metrics are the candidate's plus small noise.
"""

import os

import numpy as np
import pandas as pd

from graspq_core.errors import InputError
from graspq_core.constants import METRIC_NAMES as METRICS
from graspq_core.datasets_io import CANDIDATE_EXTRA
from graspq_core.labels import table_labels

# thesis Table 4.3 P10 / P90, used to draw plausible values and to normalise
_P10 = dict(QA1=0.0398, QA2=0.0671, QA3=0.0267, QB1=0.2764, QB2=0.0237, QB3=0.2648, QC1=0.0,
            QC2=0.0013, QD1=0.2116, QD2=0.0)
_P90 = dict(QA1=0.9820, QA2=35.6456, QA3=0.4323, QB1=0.8423, QB2=0.1907, QB3=0.6892, QC1=0.0803,
            QC2=0.0499, QD1=0.8636, QD2=0.1839)
_GRAVITY = np.array([[0, 0, -1], [0, 0, 1], [1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0]], float)
_WEIGHTS = dict(QA1=0.35, QD1=0.35, QB1=0.1, QC2=0.1, QB3=0.1)
MARKER = 'SYNTHETIC'


def _sigmoid(x):
    return 1.0 / (1.0 + np.exp(-x))


def synthetic_campaign(n_objects=6, hands=('barrett', 'sdh'), candidates_per_object=8,
                       orientations=2, variants=('light', 'heavy'), tries=(3, 5),
                       unknown_rate=0.1, sharpness=30.0, gravity_effect=1.0, physics=True,
                       seed=0):
    """Draw a SYNTHETIC campaign's try table (test/demo utility, never real results).

    Parameters
    ----------
    n_objects : int, objects ``syn_obj_00`` ...
    hands : sequence of str, hand names (each hand has its own candidates)
    candidates_per_object : int, candidates per object and hand
    orientations : int in [1, 6], gravity vectors per candidate (object frame, unit)
    variants : sequence of str among ``'light'``, ``'heavy'``
    tries : (int, int), inclusive range of tries per cluster (candidate, orientation, variant)
    unknown_rate : float in [0, 1), share of tries scored UNKNOWN
    sharpness : float, slope of the success rule in the latent quality (larger: fewer Fragile)
    gravity_effect : float, weight of the gravity term in the rule
    physics : bool, add ``physics_success_rate`` (30 simulated Bernoulli draws of the true rate)
    seed : int

    Returns
    -------
    table : DataFrame, one row per try, the ``tries.csv`` columns of docs/contracts.md
    """
    if not 1 <= orientations <= len(_GRAVITY):
        raise InputError(f'orientations must be in 1..{len(_GRAVITY)}, got {orientations}')
    if tries[0] < 1 or tries[1] < tries[0]:
        raise InputError(f'tries must be a range (lo, hi) with 1 <= lo <= hi, got {tries}')
    rng = np.random.default_rng(seed)
    rows = []
    for o in range(n_objects):
        object_id = f'syn_obj_{o:02d}'
        volume = float(rng.uniform(2e-4, 2e-3))
        masses = {'light': float(rng.uniform(0.15, 0.45)), 'heavy': float(rng.uniform(0.6, 0.9))}
        for hand_index, hand in enumerate(hands):
            for c in range(candidates_per_object):
                candidate_id = f'{object_id}-{hand}-c{c:03d}'
                cand = {}
                for name in METRICS:
                    lo, hi = _P10[name], _P90[name]
                    cand[name] = float(rng.uniform(lo - 0.1 * (hi - lo), hi + 0.1 * (hi - lo)))
                cand['QA1'] = max(cand['QA1'], 0.0)
                cand['QC1'] = max(cand['QC1'], 0.0)
                cand['QA3'] = 0.4 * cand['QA1'] + rng.normal(0, 0.02)  # QA1-QA3 correlate
                z = sum(w * (cand[k] - _P10[k]) / (_P90[k] - _P10[k]) for k, w in _WEIGHTS.items())
                hand_bias = 0.3 * (hand_index - 0.5)
                u = rng.normal(size=3)
                u /= np.linalg.norm(u)
                gravity_ids = rng.choice(len(_GRAVITY), size=orientations, replace=False)
                gravity_ids[0] = 0  # canonical pose always tried
                for orientation_id, gi in enumerate(gravity_ids):
                    g = _GRAVITY[gi]
                    for variant in variants:
                        mass = masses[variant]
                        cluster_id = f'{candidate_id}-o{orientation_id}-{variant}'
                        base = (sharpness * (z - 0.45) - 2.0 * (mass - 0.45)
                                + gravity_effect * float(g @ u) + hand_bias)
                        physics_rate = float(rng.binomial(30, _sigmoid(base)) / 30)
                        for t in range(int(rng.integers(tries[0], tries[1] + 1))):
                            row = dict(
                                try_id=f'{cluster_id}-t{t}', cluster_id=cluster_id,
                                group_id=candidate_id, candidate_id=candidate_id,
                                object_id=object_id, hand=hand, variant=variant,
                                object_mass=mass, object_volume=volume,
                                orientation_id=orientation_id, gravity_x=g[0], gravity_y=g[1],
                                gravity_z=g[2], try_index=t)
                            if rng.random() < unknown_rate:
                                row.update(score='UNKNOWN', reason='synthetic_unknown',
                                           last_step=4, lift_height=0.0, hold_time=0.0)
                            else:
                                ok = rng.random() < _sigmoid(base + rng.normal(0, 0.5))
                                row.update(score='SUCCESS' if ok else 'FAIL',
                                           reason='synthetic_held' if ok else 'synthetic_dropped',
                                           last_step=10 if ok else 7,
                                           lift_height=0.15 if ok else 0.0,
                                           hold_time=3.0 if ok else float(rng.uniform(0, 3)))
                            for name in METRICS:
                                spread = 0.03 * (_P90[name] - _P10[name])
                                value = max(cand[name] + rng.normal(0, spread), 0.0) \
                                    if name != 'QB1' else cand[name] + rng.normal(0, spread)
                                row[name] = value
                                row[f'{name}_n'] = (value - _P10[name]) / (_P90[name] - _P10[name])
                                row[f'cand_{name}'] = cand[name]
                            row['force_closure'] = bool(row['QA1'] > 0.05)
                            if physics:
                                row['physics_success_rate'] = physics_rate
                            rows.append(row)
    table = pd.DataFrame(rows)
    for name in CANDIDATE_EXTRA:   # not simulated: unknown, as in a table that predates them
        table[f'cand_{name}'] = float('nan')
    table['cluster_label'] = table_labels(table, 'cluster_id')
    table['group_label'] = table_labels(table, 'group_id')
    return table


def write_synthetic_campaign(directory, **kwargs):
    """Write :func:`synthetic_campaign` to ``directory/tries.csv`` plus a ``SYNTHETIC`` marker.

    Returns
    -------
    path : str, the CSV written
    """
    os.makedirs(directory, exist_ok=True)
    table = synthetic_campaign(**kwargs)
    path = os.path.join(directory, 'tries.csv')
    table.to_csv(path, index=False)
    with open(os.path.join(directory, MARKER), 'w') as f:
        f.write('SYNTHETIC data from graspq_core.learning.synthetic: tests and demos only, '
                'never real results.\n')
    return path
