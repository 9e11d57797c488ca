"""The physics metric baseline (in the style of Kappler et al. 2015, which the thesis compares
against): the success rate of N dynamic simulations of a candidate under perturbations.

Each simulation is a full lift-protocol try (:func:`~graspq_core.execution.protocol.run_try`)
of the candidate with its hand pose perturbed in the hand frame (Gaussian, 1 cm per axis and
0.1 rad per axis by default, as the thesis's sensitivity study) and its own tracking and arm
noise. Not-valid tries (unreachable perturbations) do not count; the rate is SUCCESS / valid.
The compute cost per candidate is measured and reported beside the rate.
"""

import os
import time

import numpy as np

from graspq_core.engine import make_engine
from graspq_core.engine import progress as engine_progress
from graspq_core.errors import InputError
from graspq_core.execution.worker import cached_world


def perturbed(candidate, rng, sigma_t=0.01, sigma_r=0.1):
    """A copy of ``candidate`` with its hand pose perturbed in the hand frame."""
    import dataclasses

    from scipy.spatial.transform import Rotation

    from graspq_core.types import Pose
    m = candidate.pose.matrix()
    delta = np.eye(4)
    delta[:3, :3] = Rotation.from_rotvec(rng.normal(0.0, sigma_r, 3)).as_matrix()
    delta[:3, 3] = rng.normal(0.0, sigma_t, 3)
    return dataclasses.replace(candidate, pose=Pose.from_matrix(m @ delta, candidate.pose.frame_id))


def physics_rate(world, kin, candidate, n=30, orientation_id=0, seed=0, sigma_t=0.01,
                 sigma_r=0.1):
    """(success rate over valid tries, valid tries, seconds) of ``n`` perturbed simulations."""
    from graspq_core.execution.protocol import run_try
    rng = np.random.default_rng(seed)
    start = time.perf_counter()
    outcomes = []
    for i in range(int(n)):
        tried = run_try(world, kin, perturbed(candidate, rng, sigma_t, sigma_r), orientation_id,
                        rng, i, record_stream=False)
        outcomes.append(tried.record.score)
    valid = [s for s in outcomes if s != 'UNKNOWN']
    rate = float(np.mean([s == 'SUCCESS' for s in valid])) if valid else float('nan')
    return rate, len(valid), time.perf_counter() - start


def _task(task):
    world, kin = cached_world({'name': task['object_id'], 'variant': task['variant']},
                              task['hand'])
    rate, valid, seconds = physics_rate(world, kin, task['candidate'], task['n'],
                                        task['orientation_id'], task['seed'])
    return task['group_id'], rate, valid, seconds


def annotate(data_dir, n=30, objects=None, seed=0, jobs=None, progress=True, engine=None,
             address=None):
    """Add ``physics_success_rate`` and ``physics_seconds`` columns to ``data_dir/tries.csv``.

    One value per group (candidate): its perturbed simulations run on the light variant in the
    candidate's first recorded orientation. The candidate poses come from the campaign's
    ``runs/<object>__<hand>/candidates.csv`` tables. ``objects`` restricts the work (e.g. to the
    held-out test objects); other rows keep NaN. ``engine``, ``address``: the engine
    (:func:`graspq_core.engine.make_engine`; default local).
    """
    import pandas as pd

    from graspq_core.execution.campaign import candidates_from_table
    from graspq_core.hands import load_hand
    path = os.path.join(data_dir, 'tries.csv')
    if not os.path.isfile(path):
        raise InputError(f'{data_dir}: no tries.csv')
    table = pd.read_csv(path)
    groups = table.drop_duplicates('group_id')
    if objects:
        groups = groups[groups.object_id.isin(objects)]
    tasks, lookup = [], {}
    for (object_id, hand), rows in groups.groupby(['object_id', 'hand']):
        cand_path = os.path.join(data_dir, 'runs', f'{object_id}__{hand}', 'candidates.csv')
        if not os.path.isfile(cand_path):
            raise InputError(f'{cand_path} missing: annotate needs the campaign folder')
        if (object_id, hand) not in lookup:
            lookup[(object_id, hand)] = {c.id: c for c, _, _ in
                                         candidates_from_table(cand_path, load_hand(hand))}
        for _, row in rows.iterrows():
            cand = lookup[(object_id, hand)].get(row.candidate_id)
            if cand is not None:
                cand.object_id = object_id
                tasks.append({'object_id': object_id, 'hand': hand, 'variant': 'light',
                              'candidate': cand, 'group_id': row.group_id, 'n': n,
                              'orientation_id': int(row.orientation_id), 'seed': seed})
    results = {}
    with make_engine(engine, jobs, address) as pool, \
            engine_progress(len(tasks), 'physics metric', 'candidate', progress) as bar:
        for group_id, rate, valid, seconds in pool.map(_task, tasks):
            results[group_id] = (rate, valid, seconds)
            bar.update(1)
        engine_summary = pool.summary()
    # earlier annotations of other objects are kept
    for column, pick in (('physics_success_rate', 0), ('physics_seconds', 2)):
        new = table.group_id.map(lambda g, pick=pick: results[g][pick] if g in results else np.nan)
        table[column] = new.fillna(table[column]) if column in table else new
    tmp = path + '.tmp'
    table.to_csv(tmp, index=False)
    os.replace(tmp, path)
    seconds = [r[2] for r in results.values()]
    return {'candidates': len(results), 'n': n, 'table': path,
            'seconds_per_candidate': float(np.mean(seconds)) if seconds else float('nan'),
            'engine': engine_summary}
