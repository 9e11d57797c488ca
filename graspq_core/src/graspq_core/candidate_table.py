"""Candidate tables: generate candidates, close them in parallel, write ``candidates.csv``.

One row per candidate, the columns of docs/contracts.md (plus ``joint_positions``, the final
joints as JSON). The pose columns are the pose the hand closed from (after the closure's approach
to contact, see :class:`graspq_core.closure.ClosureSettings`). The table is resumable: candidate
ids already in the file are skipped and new rows appended.
"""

import csv
import json
import math
import os
import time
from typing import Any

import numpy as np

from graspq_core.constants import METRIC_NAMES
from graspq_core.engine import make_engine
from graspq_core.engine import progress as engine_progress
from graspq_core.errors import InputError

COLUMNS = (['candidate_id', 'object_id', 'hand', 'orientation_id', 'status', 'n_contacts',
            'pose_x', 'pose_y', 'pose_z', 'pose_qx', 'pose_qy', 'pose_qz', 'pose_qw',
            'preshape_index', 'preshape', 'alpha', 'standoff', 'roll']
           + list(METRIC_NAMES) + [f'{m}_n' for m in METRIC_NAMES]
           + ['force_closure', 'contacts', 'joint_positions'])


def _num(value):
    value = float(value)
    return '' if math.isnan(value) else repr(value)


def candidate_row(candidate, result):
    """One table row for a candidate and its :class:`ClosureResult`.

    Returns
    -------
    dict column -> str or number
    """
    grasp = result.grasp
    pose = grasp.hand_pose if grasp is not None else candidate.pose
    approach = candidate.approach or {}
    row = {'candidate_id': candidate.id, 'object_id': candidate.object_id,
           'hand': candidate.hand, 'orientation_id': int(result.info.get('orientation_id', 0)),
           'status': result.status,
           'n_contacts': len(grasp.contacts) if grasp is not None else 0,
           'preshape_index': candidate.preshape_index,
           'preshape': json.dumps({k: round(float(v), 9) for k, v in candidate.preshape.items()},
                                  separators=(',', ':')),
           'alpha': _num(approach.get('alpha', math.nan)),
           'standoff': _num(approach.get('standoff', math.nan)),
           'roll': _num(approach.get('roll', math.nan))}
    for key, value in zip(('pose_x', 'pose_y', 'pose_z'), pose.position):
        row[key] = _num(value)
    for key, value in zip(('pose_qx', 'pose_qy', 'pose_qz', 'pose_qw'), pose.quaternion):
        row[key] = _num(value)
    metrics = result.metrics
    raw = metrics.raw if metrics is not None else {}
    norm = metrics.normalized if metrics is not None else {}
    for name in METRIC_NAMES:
        row[name] = _num(raw.get(name, math.nan))
        row[f'{name}_n'] = _num(norm.get(name, math.nan))
    row['force_closure'] = int(bool(metrics.force_closure)) if metrics is not None else 0
    contacts = [] if grasp is None else [
        {'point': np.round(c.point, 6).tolist(), 'normal': np.round(c.normal, 6).tolist(),
         'link': c.link, 'joints': list(c.joints)} for c in grasp.contacts]
    row['contacts'] = json.dumps(contacts, separators=(',', ':'))
    joints = {} if grasp is None or grasp.joint_positions is None else {
        n: round(float(q), 6) for n, q in zip(grasp.joint_names, grasp.joint_positions)}
    row['joint_positions'] = json.dumps(joints, separators=(',', ':'))
    return row


def table_name(orientation_id=0):
    """The file name of the candidate table of a resting pose."""
    if int(orientation_id) == 0:
        return 'candidates.csv'
    return f'candidates_o{int(orientation_id)}.csv'


def done_ids(path):
    """Candidate ids already in a table (empty when the file does not exist)."""
    if not os.path.isfile(path):
        return set()
    with open(path, newline='') as f:
        reader = csv.DictReader(f)
        if reader.fieldnames is None:
            return set()
        if 'candidate_id' not in reader.fieldnames:
            raise InputError(f'{path} is not a candidate table (no candidate_id column)')
        return {row['candidate_id'] for row in reader}


_WORKER: dict[str, Any] = {}


def _init_worker(obj, hand, orientation_id=0):
    from graspq_core.hands import load_hand
    _WORKER['object'] = obj
    _WORKER['hand'] = load_hand(hand)
    _WORKER['orientation_id'] = int(orientation_id)


def _close_chunk(candidates):
    from graspq_core.closure import close_candidate
    rows = []
    for cand in candidates:
        result = close_candidate(_WORKER['object'], _WORKER['hand'], cand,
                                 _WORKER['orientation_id'])
        rows.append(candidate_row(cand, result))
    return rows


def generate_table(object_spec, hand_name, out_dir, max_candidates=1000, seed=0, jobs=None,
                   params=None, progress=True, chunk_size=8, engine=None, address=None,
                   orientation_id=0):
    """Generate, close and evaluate candidates into ``out_dir/candidates.csv``.

    The object rests on the table in stable pose ``orientation_id`` (:mod:`graspq_core.closure`);
    a table closed in another pose is written as ``candidates_o<K>.csv``.

    Parameters
    ----------
    object_spec : dict, keyword arguments of :func:`graspq_core.objects.load_object`
    hand_name : str
    out_dir : str or Path
    max_candidates : int
    seed : int
    jobs : int or None, worker processes (default: all cores); 1 runs in this process
    engine, address : the engine (:func:`graspq_core.engine.make_engine`; default local)
    params : CandidateParams or None (the table sampler's defaults with ``max_candidates``)
    progress : bool, tqdm bar on stderr
    chunk_size : int, candidates per task
    orientation_id : int, the stable pose the object rests in (0: the most probable)

    Returns
    -------
    dict summary: path, generated, skipped (already in the table), closed, in_collision,
    no_contact, with_contact, force_closure, elapsed_s, engine (per-worker closures/h and
    overhead, :meth:`graspq_core.engine.stats.TaskLog.summary`)
    """
    from graspq_core.candidates import CandidateParams, generate_candidates, resting_on
    from graspq_core.hands import load_hand
    from graspq_core.objects import load_object

    start = time.perf_counter()
    obj = load_object(**object_spec)
    hand = load_hand(hand_name)
    params = params or CandidateParams(max_candidates=max_candidates)
    if params.sampler == 'table':   # candidates for the object resting in this pose
        params = resting_on(params, obj, orientation_id)
    candidates = generate_candidates(obj, hand, params, seed=seed)
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(str(out_dir), table_name(orientation_id))
    done = done_ids(path)
    todo = [c for c in candidates if c.id not in done]
    counts = {'ok': 0, 'in_collision': 0, 'no_contact': 0}
    force_closure = 0
    new_file = not os.path.isfile(path) or os.path.getsize(path) == 0
    chunks = [todo[i:i + chunk_size] for i in range(0, len(todo), chunk_size)]
    with open(path, 'a', newline='') as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        if new_file:
            writer.writeheader()
        bar = engine_progress(len(todo), f'{obj.id} x {hand.name}', 'cand', progress)
        with make_engine(engine, jobs, address, _init_worker,
                         (obj, hand, orientation_id)) as pool:
            for rows in pool.map(_close_chunk, chunks, weight=len):
                for row in rows:
                    writer.writerow(row)
                    counts[row['status']] += 1
                    force_closure += int(row['force_closure'])
                f.flush()  # resumable: every finished chunk is on disk
                bar.update(len(rows))
            engine_summary = pool.summary('closures')
        bar.close()
    return {'path': path, 'object': obj.id, 'hand': hand.name,
            'orientation_id': int(orientation_id), 'generated': len(candidates),
            'skipped': len(candidates) - len(todo), 'closed': len(todo),
            'in_collision': counts['in_collision'], 'no_contact': counts['no_contact'],
            'with_contact': counts['ok'], 'force_closure': force_closure,
            'elapsed_s': round(time.perf_counter() - start, 3), 'engine': engine_summary}


def read_table(path):
    """Rows of a candidate table as dicts (strings as stored)."""
    if not os.path.isfile(path):
        raise InputError(f'no candidate table at {path}')
    with open(path, newline='') as f:
        return list(csv.DictReader(f))
