"""Grasp tables: the closures of an object and a hand, computed once and kept on disk.

A closure is in the object frame and depends on which of its stable poses the object rests in
(the gravity direction and the table under it), not on where on the table it stands, so the
ranking does not close a candidate twice: a table holds, for one (object mesh and mass, hand,
generator settings), the generated candidates and the closure (grasp and metrics) of every
(candidate, resting pose) closed so far. A RankGrasps call takes its candidates from the table,
closes only those it needs that the table lacks (on all cores, :func:`close_many`), adds them,
and filters (support, reachability) and predicts as before. ``graspq tables build`` closes every
candidate ahead of time.

Key (:func:`table_key`): the mesh hash, object id (candidate ids carry the id) and mass, the
collision settings, a digest of the hand's files (hand.yaml, hand.urdf), the candidate parameters
and seed, the simulation settings (:func:`graspq_core.simulation.config.load_config`), and a
digest of the source of the code that makes a closure (closure/, simulation/, hands/, metrics/,
candidates/, objects/collision.py and model.py:
:data:`graspq_core.closure.cache.CODE`); a change in any of them gives another key, so a stale
table is never read. Tables live in ``cache_dir()/tables/<key>.npz`` (numpy
arrays only, no pickle), written atomically; the last few are also kept in memory.
docs/objects-and-candidates.md, "Grasp tables".
"""

import hashlib
import json
import os
import tempfile
import threading
from dataclasses import asdict
from typing import Any

import numpy as np

from graspq_core.caching import BoundedCache
from graspq_core.closure.cache import code_digest, config_digest, hand_digest, mesh_digest
from graspq_core.constants import METRIC_NAMES
from graspq_core.engine import as_choice, default_jobs, make_engine
from graspq_core.errors import InputError

#: Bump when the file layout changes.
FORMAT = 3
#: Fewer missing candidates than this are closed in the calling process (a pool costs ~1 s).
PARALLEL_MIN = 24
#: Candidates per pool task.
CHUNK = 8
_TABLES = BoundedCache(16)          # key -> GraspTable
_ENGINES = BoundedCache(2, on_evict=lambda engine: engine.close())
_LOCK = threading.Lock()


def tables_dir():
    """``cache_dir()/tables`` (created if missing)."""
    from graspq_core.objects.cache import cache_dir
    path = cache_dir() / 'tables'
    path.mkdir(exist_ok=True)
    return path


def table_key(obj, hand, params, seed):
    """The key of the table of an object, a hand and candidate settings.

    Parameters
    ----------
    obj : ObjectModel; hand : HandModel; params : CandidateParams; seed : int

    Returns
    -------
    str, 16 hex digits
    """
    from graspq_core.objects.collision import DEFAULT_SETTINGS
    collision = obj.collision_settings or DEFAULT_SETTINGS
    text = json.dumps({
        'format': FORMAT, 'mesh': mesh_digest(obj), 'object_id': obj.id,
        'mass': round(float(obj.mass), 9), 'collision': collision.key(),
        'hand': hand_digest(hand),
        'params': {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(params).items()},
        'seed': int(seed), 'simulation': config_digest(), 'code': code_digest()},
        sort_keys=True, default=float)
    return hashlib.sha1(text.encode()).hexdigest()[:16]


class GraspTable:
    """The candidates of one (object, hand, settings) and the closures made of them so far.

    Attributes
    ----------
    key : str
    candidates : list of candidates.Candidate, as generated
    results : dict (candidate id, resting pose index) -> closure.ClosureResult
    """

    def __init__(self, key, candidates, results=None):
        self.key = key
        self.candidates = candidates
        self.results = dict(results or {})
        self.lock = threading.Lock()

    @property
    def path(self):
        return tables_dir() / f'{self.key}.npz'

    def missing(self, candidates, orientation_id=0):
        """The candidates (of ``candidates``) not closed yet in resting pose ``orientation_id``."""
        return [c for c in candidates if (c.id, int(orientation_id)) not in self.results]

    def save(self):
        """Write the table (atomically) to :attr:`path`."""
        arrays = _pack(self.candidates, self.results)
        fd, tmp = tempfile.mkstemp(dir=tables_dir(), prefix=self.key, suffix='.tmp.npz')
        os.close(fd)
        np.savez(tmp, **arrays)
        os.replace(tmp, self.path)


def load_table(obj, hand, params, seed):
    """The table of an object, hand and candidate settings: from memory, from disk, or new
    (candidates generated, nothing closed).

    Returns
    -------
    GraspTable
    """
    from graspq_core.candidates import generate_candidates
    key = table_key(obj, hand, params, seed)
    with _LOCK:
        if key in _TABLES:
            return _TABLES.get(key, None)

    def make():
        path = tables_dir() / f'{key}.npz'
        if path.exists():
            try:
                return GraspTable(key, *_unpack(np.load(path, allow_pickle=False), obj, hand))
            except (OSError, ValueError, KeyError):
                pass  # a damaged file is rebuilt
        return GraspTable(key, generate_candidates(obj, hand, params, seed=seed))

    table = make()
    with _LOCK:
        return _TABLES.get(key, lambda: table)


def forget_tables():
    """Drop the tables kept in memory (the files stay)."""
    with _LOCK:
        _TABLES.clear()


# --- closing on all cores ----------------------------------------------------------------------
_WORKER: dict[str, Any] = {}


def _init_worker(obj, hand_ref):
    from graspq_core.hands import load_hand
    _WORKER['object'] = obj
    _WORKER['hand'] = load_hand(hand_ref)


def _close_chunk(task):
    from graspq_core.closure import close_candidate
    candidates, orientation_id = task
    return [close_candidate(_WORKER['object'], _WORKER['hand'], c, orientation_id)
            for c in candidates]


def close_many(obj, hand, candidates, orientation_id=0, jobs=None, engine=None):
    """Close candidates on ``jobs`` worker processes (default all cores), or on a Ray cluster
    (``engine``, see :func:`graspq_core.engine.make_engine`), the object resting in stable pose
    ``orientation_id``.

    A batch smaller than :data:`PARALLEL_MIN`, or one job, runs in this process. The workers of
    the last two (object, hand, jobs, engine) stay up for the next call.

    Returns
    -------
    list of closure.ClosureResult, in candidate order
    """
    from graspq_core.closure import close_candidate
    choice = as_choice(engine)
    if choice.name == 'local':
        jobs = default_jobs(jobs)
        if jobs == 1 or len(candidates) < PARALLEL_MIN:
            return [close_candidate(obj, hand, c, orientation_id) for c in candidates]
    _ = obj.collision  # build (or read) the collision geometry once, before the workers need it
    key = (mesh_digest(obj), obj.id, hand_digest(hand), str(hand.urdf_path.parent), jobs,
           choice)
    with _LOCK:
        engine = _ENGINES.get(key, lambda: make_engine(choice, jobs, initializer=_init_worker,
                                                       initargs=(obj, hand)))
    chunks = [(candidates[i:i + CHUNK], int(orientation_id))
              for i in range(0, len(candidates), CHUNK)]
    out = []
    for results in engine.map(_close_chunk, chunks):
        out.extend(results)
    return out


def shutdown():
    """Stop the closing workers."""
    with _LOCK:
        _ENGINES.clear()


def closures(table, obj, hand, candidates, orientation_id=0, jobs=None, save=True, engine=None):
    """The closures of ``candidates`` in resting pose ``orientation_id`` from ``table``, closing
    (and adding) the missing ones.

    Returns
    -------
    list of closure.ClosureResult (the table's own objects: copy before changing them)
    """
    from graspq_core.closure.cache import CLOSURES, closure_key
    o = int(orientation_id)
    with table.lock:
        todo = table.missing(candidates, o)
        if todo:
            # the process's closures (the evaluator's path) first: a closing is a function of
            # its inputs, so one made elsewhere for the same inputs is this one
            keys = [closure_key(obj, hand, c, o) for c in todo]
            found = [CLOSURES.get(k) for k in keys]
            new = [c for c, r in zip(todo, found) if r is None]
            closed = iter(close_many(obj, hand, new, o, jobs, engine) if new else ())
            for c, k, r in zip(todo, keys, found):
                if r is None:
                    r = next(closed)
                    CLOSURES.put(k, r)
                else:
                    r.info.pop('cached')   # in the table it is a closure like the others
                table.results[(c.id, o)] = r
            if save:
                table.save()
        return [table.results[(c.id, o)] for c in candidates]


def build(obj, hand, params, seed=0, jobs=None, engine=None, orientation_ids=(0,)):
    """Close every candidate of a table in the given resting poses (``graspq tables build``;
    ``engine``: see :func:`graspq_core.engine.make_engine`).

    Returns
    -------
    dict: key, path, candidates, closed (now), statuses (counts over the table)
    """
    table = load_table(obj, hand, params, seed)
    todo = 0
    for o in orientation_ids:
        todo += len(table.missing(table.candidates, o))
        closures(table, obj, hand, table.candidates, o, jobs, engine=engine)
    if not todo and not table.path.exists():
        table.save()
    statuses: dict[str, int] = {}
    for r in table.results.values():
        statuses[r.status] = statuses.get(r.status, 0) + 1
    return {'object': obj.id, 'hand': hand.name, 'key': table.key, 'path': str(table.path),
            'candidates': len(table.candidates), 'closed': todo, 'statuses': statuses}


# --- file layout -------------------------------------------------------------------------------
_INFO_ARRAYS = ('targets', 'forces', 'driving')
#: approach fields besides the thesis's: numbers (0 when absent) and labels ('' when absent)
APPROACH_EXTRA = ('support_margin', 'clearance')
APPROACH_LABELS = ('kind', 'spread')


def _json_info(info):
    # the pybullet client that closed it means nothing once stored
    return json.dumps({k: (v.tolist() if isinstance(v, np.ndarray) else v)
                       for k, v in (info or {}).items() if k != 'client'}, default=float)


def _pack(candidates, results):
    """Arrays of a table: candidates (all) and their closures (where closed)."""
    n = len(candidates)
    a = {'format': np.array(FORMAT)}
    a['ids'] = np.array([c.id for c in candidates], dtype=str)
    a['object_id'] = np.array(candidates[0].object_id if candidates else '')
    a['preshape_index'] = np.array([c.preshape_index for c in candidates], dtype=int)
    # every candidate's own preshape: the table sampler's are not among the hand's preshapes
    joints = sorted({name for c in candidates for name in c.preshape})
    a['preshape_joints'] = np.array(joints, dtype=str)
    a['preshape_values'] = np.array([[c.preshape.get(j, np.nan) for j in joints]
                                     for c in candidates], dtype=float).reshape(n, len(joints))
    a['pose'] = np.array([np.r_[c.pose.position, c.pose.quaternion] for c in candidates],
                         dtype=float).reshape(n, 7)
    for name in ('ray_origin', 'surface_point', 'surface_normal', 'direction'):
        a[f'approach_{name}'] = np.array([c.approach[name] for c in candidates],
                                         dtype=float).reshape(n, 3)
    for name in ('alpha', 'standoff', 'roll'):
        a[f'approach_{name}'] = np.array([c.approach[name] for c in candidates], dtype=float)
    for name in APPROACH_EXTRA:
        a[f'approach_{name}'] = np.array([float(c.approach.get(name, 0.0) or 0.0)
                                          for c in candidates], dtype=float)
    for name in APPROACH_LABELS:
        a[f'approach_{name}'] = np.array([str(c.approach.get(name, '')) for c in candidates],
                                         dtype=str).reshape(n)
    index = {c.id: i for i, c in enumerate(candidates)}
    posed = [(index[cid], o, r) for (cid, o), r in sorted(results.items()) if cid in index]
    a['closed'] = np.array([i for i, _, _ in posed], dtype=int)
    a['orientation'] = np.array([o for _, o, _ in posed], dtype=int)
    done = [(i, r) for i, _, r in posed]
    a['status'] = np.array([r.status for _, r in done], dtype=str).reshape(-1)
    a['steps'] = np.array([r.steps for _, r in done], dtype=int)
    a['info'] = np.array([_json_info(r.info) for _, r in done], dtype=str).reshape(-1)
    grasps = [(k, r.grasp) for k, (_, r) in enumerate(done) if r.grasp is not None]
    a['has_grasp'] = np.array([k for k, _ in grasps], dtype=int)
    a['hand_pose'] = np.array([np.r_[g.hand_pose.position, g.hand_pose.quaternion]
                               for _, g in grasps], dtype=float).reshape(-1, 7)
    a['joint_names'] = np.array(grasps[0][1].joint_names if grasps else (), dtype=str)
    a['joint_positions'] = np.array([g.joint_positions for _, g in grasps],
                                    dtype=float).reshape(len(grasps), len(a['joint_names']))
    joints = [g.joints for _, g in grasps]
    q = len(joints[0]) if joints else 0
    a['jn_names'] = np.array([j.name for j in joints[0]] if q else (), dtype=str)
    a['jn_types'] = np.array([j.type for j in joints[0]] if q else (), dtype=str)
    for field in ('origin', 'axis'):
        a[f'jn_{field}'] = np.array([[getattr(j, field) for j in js] for js in joints],
                                    dtype=float).reshape(len(grasps), q, 3)
    for field in ('position', 'lower', 'upper'):
        a[f'jn_{field}'] = np.array([[getattr(j, field) for j in js] for js in joints],
                                    dtype=float).reshape(len(grasps), q)
    counts = [len(g.contacts) for _, g in grasps]
    a['contact_offsets'] = np.r_[0, np.cumsum(counts)].astype(int)
    contacts = [c for _, g in grasps for c in g.contacts]
    a['contact_point'] = np.array([c.point for c in contacts], dtype=float).reshape(-1, 3)
    a['contact_normal'] = np.array([c.normal for c in contacts], dtype=float).reshape(-1, 3)
    a['contact_force'] = np.array([c.force for c in contacts], dtype=float)
    a['contact_link'] = np.array([c.link for c in contacts], dtype=str).reshape(-1)
    metrics = [(k, r.metrics) for k, (_, r) in enumerate(done) if r.metrics is not None]
    a['has_metrics'] = np.array([k for k, _ in metrics], dtype=int)
    m = len(METRIC_NAMES)
    for field in ('values', 'normalized_values', 'grade_codes'):
        a[f'm_{field}'] = np.array([getattr(x, field) for _, x in metrics]).reshape(-1, m)
    for field in ('force_closure', 'polygon_area', 'hull_volume', 'n_contacts'):
        a[f'm_{field}'] = np.array([getattr(x, field) for _, x in metrics], dtype=float)
    a['m_error'] = np.array([x.error or '' for _, x in metrics], dtype=str).reshape(-1)
    return a


def _unpack(a, obj, hand):
    """(candidates, results) of a table's arrays (the hand gives preshapes and link chains)."""
    from graspq_core.candidates import Candidate
    from graspq_core.closure import ClosureResult
    from graspq_core.metrics.evaluate import MetricResult
    from graspq_core.types import Contact, Grasp, Joint, Pose
    if int(a['format']) != FORMAT:
        raise ValueError('table format')
    object_id = str(a['object_id'])
    joints = a['preshape_joints'].tolist()
    candidates = []
    for i, cid in enumerate(a['ids'].tolist()):
        p = int(a['preshape_index'][i])
        approach = {name: a[f'approach_{name}'][i].copy()
                    for name in ('ray_origin', 'surface_point', 'surface_normal', 'direction')}
        approach.update({name: float(a[f'approach_{name}'][i])
                         for name in ('alpha', 'standoff', 'roll') + APPROACH_EXTRA})
        approach.update({name: str(a[f'approach_{name}'][i]) for name in APPROACH_LABELS})
        preshape = {j: float(v) for j, v in zip(joints, a['preshape_values'][i])
                    if not np.isnan(v)}
        candidates.append(Candidate(
            id=cid, object_id=object_id, hand=hand.name,
            pose=Pose(a['pose'][i, :3].copy(), a['pose'][i, 3:].copy(), 'object'),
            preshape=preshape, preshape_index=p, approach=approach))
    grasps = {}
    names = tuple(a['joint_names'].tolist())
    jn_names, jn_types = a['jn_names'].tolist(), a['jn_types'].tolist()
    links = a['contact_link'].tolist()
    chains = hand.link_chains
    for g, k in enumerate(a['has_grasp'].tolist()):
        lo, hi = int(a['contact_offsets'][g]), int(a['contact_offsets'][g + 1])
        contacts = [Contact(point=a['contact_point'][j].copy(),
                            normal=a['contact_normal'][j].copy(), link=links[j],
                            joints=tuple(chains.get(links[j], ())),
                            force=float(a['contact_force'][j])) for j in range(lo, hi)]
        joints = [Joint(jn_names[q], jn_types[q], a['jn_origin'][g, q].copy(),
                        a['jn_axis'][g, q].copy(), float(a['jn_position'][g, q]),
                        float(a['jn_lower'][g, q]), float(a['jn_upper'][g, q]))
                  for q in range(len(jn_names))]
        grasps[k] = Grasp(contacts=contacts, joints=joints,
                          hand_pose=Pose(a['hand_pose'][g, :3].copy(), a['hand_pose'][g, 3:].copy(),
                                         'object'),
                          joint_names=names, joint_positions=a['joint_positions'][g].copy())
    metrics = {}
    for g, k in enumerate(a['has_metrics'].tolist()):
        metrics[k] = MetricResult(
            a['m_values'][g].copy(), a['m_normalized_values'][g].copy(),
            a['m_grade_codes'][g].astype(int), bool(a['m_force_closure'][g]),
            float(a['m_polygon_area'][g]), float(a['m_hull_volume'][g]),
            int(a['m_n_contacts'][g]), str(a['m_error'][g]) or None)
    results = {}
    statuses, steps, infos = a['status'].tolist(), a['steps'].tolist(), a['info'].tolist()
    orientations = a['orientation'].tolist()
    for k, i in enumerate(a['closed'].tolist()):
        info = json.loads(infos[k])
        for name in _INFO_ARRAYS:
            if name in info:
                info[name] = np.asarray(info[name])
        results[(candidates[i].id, int(orientations[k]))] = ClosureResult(
            statuses[k], grasps.get(k), metrics.get(k), int(steps[k]), info)
    return candidates, results


def table_for(obj, hand, max_candidates=None, seed=0, params=None):
    """:func:`load_table` with the generator's defaults and a candidate cap (the ranking's)."""
    from graspq_core.candidates import CandidateParams
    params = params or CandidateParams()
    if max_candidates:
        params = CandidateParams(**{**params.__dict__, 'max_candidates': int(max_candidates)})
    if params.max_candidates is None or int(params.max_candidates) < 1:
        raise InputError('a grasp table needs a candidate cap of at least 1')
    return load_table(obj, hand, params.validate(), int(seed))
