"""Execution campaigns: pick candidates, run their clusters of tries on all cores, log them.

``run_campaign`` replaces the thesis's human operator (who picked feasible candidates and object
orientations) by a selection strategy over feasible candidates:

``best``
    highest quality first; quality = mean of the candidate's normalised metrics (NaN ignored).
``random``
    uniformly at random (seeded).
``stratified``
    the feasible candidates sorted by quality and cut into ``top`` equal strata, one drawn at
    random from each, so that good, fair and bad grasps are all tried.
``predicted``
    highest predicted success first: the ranking model (``model``, default the shipped one) on the
    candidate's static-closure metrics and its context (mass, volume, gravity of its first
    feasible resting pose), what ``graspq rank`` orders by.

A candidate is feasible under an orientation when step 3 of the protocol passes with the true
object pose (no noise) and the robot at least ``protocol.select_clearance`` from the table (so
that tracking and arm noise rarely turn it infeasible). Each selected candidate gives one cluster
per feasible orientation (of the ``orientations`` most probable stable poses) and variant.
Outputs: ``tries.csv`` (appended after every cluster, relabelled at the end with group labels)
and, when a bag path is given, a rosbag2 bag with every try (:class:`graspq_core.bags.BagWriter`).
A campaign is resumable: clusters already in ``tries.csv`` are skipped and the bag is appended
to.
"""

from typing import Any
import json
import math
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from graspq_core import constants
from graspq_core.closure.features import features_of_row
from graspq_core.constants import METRIC_NAMES
from graspq_core.engine import make_engine
from graspq_core.engine import progress as engine_progress
from graspq_core.errors import InputError
from graspq_core.execution import worker
from graspq_core.execution.clusters import StopRule
from graspq_core.execution.try_log import TryLog, done_clusters, label_groups
from graspq_core.labels import count_labels
from graspq_core.types import Pose

SELECTIONS = ('best', 'random', 'stratified', 'predicted')


@dataclass
class CampaignSpec:
    """What to execute.

    object_spec : dict, keyword arguments of :func:`graspq_core.objects.load_object` (no variant)
    hand : str
    top : int, candidates to select
    candidates_path : str or None, a ``candidates.csv``; None generates ``generate`` candidates
    generate : int, candidates to generate when no table is given
    sampler : 'table' | 'thesis', the candidate sampler (:mod:`graspq_core.candidates`)
    selection : 'best' | 'random' | 'stratified' | 'predicted'
    model : str or None, model directory for ``predicted`` (None: the shipped model)
    orientations : int, the most probable stable poses to try
    orientation_ids : sequence of int or None, exactly these stable poses instead
    variants : tuple of str ('light', 'heavy'); ignored for a mass/density given object
    rule : StopRule
    seed : int
    bag : str or None, bag folder
    out_dir : str or None, folder of tries.csv (default: the bag's parent, else '.')
    jobs : int or None (all cores; with the Ray engine all CPUs of the cluster)
    engine : EngineChoice, 'local', 'ray' or None (local); address : Ray cluster address
    config_path, config : execution settings file / overrides
    record_stream : bool, record poses and joints of every try for the bag
    """

    object_spec: dict
    hand: str
    top: int = 5
    candidates_path: str | None = None
    generate: int = 200
    sampler: str = 'table'
    selection: str = 'best'
    model: str | None = None
    orientations: int = 1
    orientation_ids: tuple | None = None
    variants: tuple = ('light',)
    rule: StopRule = field(default_factory=StopRule)
    seed: int = 0
    bag: str | None = None
    out_dir: str | None = None
    jobs: int | None = None
    engine: object = None
    address: str | None = None
    config_path: str | None = None
    config: dict | None = None
    record_stream: bool = True

    def validate(self):
        if self.selection not in SELECTIONS:
            raise InputError(f'unknown selection {self.selection!r} '
                             f'(known: {", ".join(SELECTIONS)})')
        if int(self.top) < 1:
            raise InputError(f'--top must be at least 1, got {self.top}')
        if int(self.orientations) < 1:
            raise InputError(f'--orientations must be at least 1, got {self.orientations}')
        if self.jobs is not None and int(self.jobs) < 1:
            raise InputError(f'--jobs must be at least 1, got {self.jobs}')
        if not self.variants:
            raise InputError('give at least one object variant')
        if self.bag is None and self.out_dir is None:
            raise InputError('give a bag folder or an output folder')
        self.rule.validate()
        return self

    @property
    def table_dir(self):
        if self.out_dir is not None:
            return Path(self.out_dir)
        assert self.bag is not None  # validate() wants one of the two
        return Path(self.bag).resolve().parent


def _float(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def closure_statuses(path):
    """dict status -> how many candidates of a ``candidates.csv`` closed that way."""
    from graspq_core.candidate_table import read_table
    return dict(Counter(row.get('status', '') for row in read_table(path)))


def _gravity(obj, orientation_id):
    from graspq_core.simulation.world import gravity_in_object
    return gravity_in_object(obj.stable_poses()[int(orientation_id)][0])


def _preshape(row, hand, index, path):
    # the row's own preshape (every table sampler candidate has one), else the hand's by index
    text = row.get('preshape') or ''
    if text:
        try:
            values = json.loads(text)
        except ValueError:
            raise InputError(f'{path}: candidate {row["candidate_id"]} has a malformed '
                             'preshape') from None
        if isinstance(values, dict) and all(isinstance(v, (int, float)) for v in values.values()):
            return {str(k): float(v) for k, v in values.items()}
        raise InputError(f'{path}: candidate {row["candidate_id"]} has a malformed preshape')
    if not 0 <= index < len(hand.preshapes):
        raise InputError(f'{path}: candidate {row["candidate_id"]} has preshape {index}, '
                         f'hand {hand.name} has {len(hand.preshapes)}')
    return dict(hand.preshapes[index])


def candidates_from_table(path, hand, obj=None):
    """Candidates (status ok) and their metrics from a ``candidates.csv``.

    With ``obj`` (the ObjectModel), the metric dict also has the candidate's ``force_closure``
    and closure features (:mod:`graspq_core.closure.features`, gravity of the stable pose each
    row was closed in): what the try table's ``cand_*`` columns record.

    Returns
    -------
    list of (Candidate, dict metric -> value, dict metric_n -> value)
    """
    from graspq_core.candidates import Candidate
    from graspq_core.candidate_table import read_table
    rows = read_table(path)
    need = ['candidate_id', 'status', 'preshape_index'] + \
        [f'pose_{k}' for k in ('x', 'y', 'z', 'qx', 'qy', 'qz', 'qw')]
    if rows and any(k not in rows[0] for k in need):
        raise InputError(f'{path} is not a candidate table (needs {", ".join(need)})')
    out = []
    for row in rows:
        if row['status'] != 'ok':
            continue
        index = int(row['preshape_index'])
        preshape = _preshape(row, hand, index, path)
        pose = Pose(np.array([_float(row[f'pose_{k}']) for k in 'xyz']),
                    np.array([_float(row[f'pose_q{k}']) for k in 'xyzw']), 'object')
        cand = Candidate(row['candidate_id'], row.get('object_id', ''), hand.name, pose,
                         preshape, index)
        # the resting pose the row was closed in rides on the candidate (not one of its fields)
        cand.orientation_id = int(_float(row.get('orientation_id', 0)) or 0)  # type: ignore[attr-defined]
        metrics = {m: _float(row.get(m)) for m in METRIC_NAMES}
        if obj is not None:
            metrics['force_closure'] = _float(row.get('force_closure'))
            gravity = _gravity(obj, int(_float(row.get('orientation_id', 0)) or 0))
            metrics.update(features_of_row(hand, row, gravity, obj.center, obj.distance_max))
        out.append((cand, metrics, {m: _float(row.get(f'{m}_n')) for m in METRIC_NAMES}))
    return out


def quality(normalized):
    """Mean of the finite normalised metrics (NaN when none): the ranking of 'best'."""
    values = np.array([v for v in normalized.values() if np.isfinite(v)])
    return float(values.mean()) if len(values) else math.nan


def predicted_success(entries, contexts, model=None):
    """(n,) float: the ranking model's success probability of each entry (Candidate, metrics,
    normalized) with its context (dict of mass, volume, gravity features)."""
    from graspq_core.learning import load_default_predictor, load_model
    from graspq_core.ranking import GraspPipeline
    predictor = load_model(model) if model else load_default_predictor()
    rows = [{**metrics, 'force_closure': metrics.get('QC1', 0.0) > 0, **context}
            for (_, metrics, _), context in zip(entries, contexts)]
    return np.array([p['success_probability'] for p in GraspPipeline.predict(predictor, rows)])


def select(entries, feasible, top, strategy, rng, scores=None):
    """Pick ``top`` feasible candidates.

    Parameters
    ----------
    entries : list of (Candidate, metrics, normalized)
    feasible : dict candidate id -> list of feasible orientation ids
    top : int; strategy : one of :data:`SELECTIONS`; rng : numpy Generator
    scores : dict candidate id -> float or None, the predicted success for 'predicted'

    Returns
    -------
    list of entries, in the order chosen
    """
    pool = [e for e in entries if feasible.get(e[0].id)]
    if not pool:
        return []
    if strategy == 'predicted':
        order = np.argsort([-scores[e[0].id] for e in pool], kind='stable')
        return [pool[i] for i in order[:top]]
    scores = np.array([quality(e[2]) for e in pool])
    scores = np.where(np.isfinite(scores), scores, -np.inf)
    ranked = [pool[i] for i in np.argsort(-scores, kind='stable')]
    if strategy == 'best':
        return ranked[:top]
    if strategy == 'random':
        return [pool[i] for i in rng.permutation(len(pool))[:top]]
    strata = np.array_split(np.arange(len(ranked)), min(top, len(ranked)))
    return [ranked[int(rng.choice(s))] for s in strata if len(s)]


def wanted_orientations(spec, obj):
    """The resting poses a campaign tries: ``orientation_ids``, or the ``orientations`` most
    probable ones."""
    n_poses = len(obj.stable_poses())
    if spec.orientation_ids is not None:
        wanted = [int(o) for o in spec.orientation_ids]
        bad = [o for o in wanted if not 0 <= o < n_poses]
        if bad:
            raise InputError(f'{obj.id} has {n_poses} stable poses; no orientation {bad[0]}')
        return wanted
    return list(range(min(int(spec.orientations), n_poses)))


def feasible_orientations(spec, entries, progress=True, reasons=None):
    """dict candidate id -> orientation ids whose step-3 check passes with the true pose.

    Parameters
    ----------
    entries : dict orientation id -> list of (Candidate, metrics, normalized), the candidates
        that closed with contact with the object resting in that pose
    reasons : Counter or None, receives the verdict of every (candidate, orientation) pair that
        failed ('ik_failed', 'table_collision')
    """
    from graspq_core.execution.feasibility import feasible
    from graspq_core.execution.protocol import lift_height
    worker.init(_settings(spec))
    world, kin = worker.get_world(spec.variants[0])
    clearance = float(world.cfg.protocol.select_clearance)
    lift = lift_height(world.obj, world.cfg)
    pairs = [(o, cand) for o, rows in entries.items() for cand, _, _ in rows]
    out: dict[str, list] = {cand.id: [] for _, cand in pairs}
    for o, cand in engine_progress(len(pairs), 'feasibility', 'cand', progress, iterable=pairs):
        grasp = world.resting_pose(o) @ cand.pose.matrix()
        reason = feasible(world, kin, grasp, cand.preshape, clearance=clearance, lift=lift)[0]
        if reason == 'ok':
            out[cand.id].append(o)
        elif reasons is not None:
            reasons[reason] += 1
    return out


def _static_frames(spec):
    """The fixed frames of the world for the bag's /tf_static: table top centre, arm base."""
    from graspq_core.simulation.config import load_config
    cfg = load_config(spec.config_path, spec.config)
    table = Pose(np.array(list(cfg.table.center_xy) + [float(cfg.table.height)]),
                 np.array([0.0, 0.0, 0.0, 1.0]), 'world')
    return [('world', 'table', table), ('world', 'iiwa_base', Pose.identity())]


def _settings(spec):
    return {'object_spec': dict(spec.object_spec), 'hand': spec.hand, 'config': spec.config,
            'config_path': spec.config_path, 'record_stream': spec.record_stream}


def _variants(spec):
    given = spec.object_spec.get('mass') is not None or spec.object_spec.get('density') is not None
    return ('custom',) if given else tuple(spec.variants)


def _candidate_entries(spec, hand, orientations, obj=None):
    """(entries by orientation, closure status counts) of the campaign's candidate tables.

    The static closure depends on the resting pose (the table under the object, gravity), so
    the candidates are closed once per wanted pose (``candidates.csv``, ``candidates_o<K>.csv``).
    A given table (``candidates_path``) holds the closures of one pose: only that pose is tried.
    """
    from graspq_core.candidate_table import generate_table
    from graspq_core.candidates import CandidateParams
    if spec.candidates_path:
        rows = candidates_from_table(spec.candidates_path, hand, obj)
        poses = {c.orientation_id for c, _, _ in rows} or {0}
        entries = {o: [e for e in rows if e[0].orientation_id == o]
                   for o in sorted(poses) if o in orientations}
        return entries, Counter(closure_statuses(spec.candidates_path))
    entries = {}
    statuses: Counter = Counter()
    for o in orientations:
        path = generate_table(dict(spec.object_spec), spec.hand, spec.table_dir,
                              max_candidates=spec.generate, seed=spec.seed, jobs=spec.jobs,
                              engine=spec.engine, address=spec.address, orientation_id=o,
                              params=CandidateParams(sampler=spec.sampler,
                                                     max_candidates=spec.generate))['path']
        entries[o] = candidates_from_table(path, hand, obj)
        statuses.update(closure_statuses(path))
    return entries, statuses


def _predicted_scores(spec, entries, feasible):
    """dict candidate id -> predicted success at its first feasible resting pose (the metrics of
    its closure in that pose)."""
    from graspq_core.ranking import ranking_context
    pool, contexts = [], []
    world, _ = worker.get_world(spec.variants[0])
    for cid, poses in feasible.items():
        if poses:
            pool.append(entries[(cid, poses[0])])
            contexts.append(ranking_context(world.obj, Pose.from_matrix(
                world.resting_pose(poses[0]), 'world')))
    if not pool:
        return {}
    p = predicted_success(pool, contexts, spec.model)
    return {c.id: float(v) for (c, _, _), v in zip(pool, p)}


def drop_summary(statuses, unfeasible, feasible, n_chosen):
    """Why candidates were not executed: dict reason -> count.

    Candidates: 'in_collision' and 'no_contact' (the static closure), 'infeasible' (no
    orientation passes step 3), 'not_selected' (feasible, not picked). Candidate-orientation
    pairs: 'ik_failed', 'table_collision' (step 3 with the true pose).
    """
    out = {k: int(v) for k, v in statuses.items() if k != 'ok' and v}
    out.update({k: int(v) for k, v in unfeasible.items() if v})
    infeasible = sum(1 for v in feasible.values() if not v)
    if infeasible:
        out['infeasible'] = infeasible
    not_selected = sum(1 for v in feasible.values() if v) - n_chosen
    if not_selected > 0:
        out['not_selected'] = not_selected
    return out


def cluster_tasks(spec, chosen, feasible, done=()):
    """One task per (selected candidate, variant, feasible orientation) whose cluster is not in
    ``done``: dicts with candidate, orientation_id, variant, rule, seed
    (:func:`graspq_core.execution.worker.run_cluster_task`)."""
    tasks = []
    for cand, _, _ in chosen:
        for variant in _variants(spec):
            for o in feasible[cand.id]:
                if constants.cluster_id(cand.id, o, variant) not in done:
                    tasks.append({'candidate': cand, 'orientation_id': o, 'variant': variant,
                                  'rule': spec.rule, 'seed': spec.seed})
    return tasks


def run_campaign(spec: CampaignSpec, progress: bool = True) -> dict[str, Any]:
    """Execute a campaign (see the module docstring).

    Returns
    -------
    dict summary: tries, scores (SUCCESS/FAIL/UNKNOWN counts), not_valid_share, clusters,
    clusters_skipped, cluster_labels, group_labels, candidates, elapsed_s (all of it),
    execution_s (running the tries), sim_s, sim_per_wall (sim_s / execution_s), table, bag,
    engine (per-worker throughput and overhead, :meth:`graspq_core.engine.stats.TaskLog.summary`)
    """
    from graspq_core.hands import load_hand

    spec.validate()
    start = time.perf_counter()
    hand = load_hand(spec.hand)
    from graspq_core.objects import load_object
    spec_object = dict(spec.object_spec)
    if spec_object.get('mass') is None and spec_object.get('density') is None:
        spec_object['variant'] = spec.variants[0]
    first_object = load_object(**spec_object)
    orientations = wanted_orientations(spec, first_object)
    by_pose, statuses = _candidate_entries(spec, hand, orientations, first_object)
    unfeasible: Counter = Counter()
    feasible = feasible_orientations(spec, by_pose, progress, unfeasible)
    by_pair = {(e[0].id, o): e for o, rows in by_pose.items() for e in rows}
    # one entry per candidate for the selection: the closure in its first feasible pose
    entries = [by_pair[(cid, poses[0])] for cid, poses in feasible.items() if poses]
    entries += [e for rows in by_pose.values() for e in rows if not feasible.get(e[0].id)]
    scores = None
    if spec.selection == 'predicted':
        scores = _predicted_scores(spec, by_pair, feasible)
    chosen = select(entries, feasible, int(spec.top), spec.selection,
                    np.random.default_rng(spec.seed), scores)
    table = spec.table_dir / 'tries.csv'
    done = done_clusters(table)
    tasks = cluster_tasks(spec, chosen, feasible, done)
    log = TryLog(table, spec.bag, _static_frames(spec) if spec.bag is not None else (),
                 {key: m for key, (_, m, _) in by_pair.items()})
    exec_start = time.perf_counter()
    with log, make_engine(spec.engine, spec.jobs, spec.address, worker.init, (_settings(spec),),
                          limit=len(tasks)) as engine, \
            engine_progress(len(tasks), f'{spec.object_spec.get("name")} x {spec.hand}',
                            'cluster', progress) as bar:
        for _, out in engine.as_completed(worker.run_cluster_task, tasks,
                                          weight=lambda out: len(out['results'])):
            log.write_cluster(out['results'])
            bar.update(1)
            bar.set_postfix(tries=log.tries, ok=log.counts['SUCCESS'], fail=log.counts['FAIL'],
                            nv=log.counts['UNKNOWN'])
        engine_summary = engine.summary('tries')
    execution_s = time.perf_counter() - exec_start
    rows, groups = label_groups(table)
    clusters_seen = {row['cluster_id']: row['cluster_label'] for row in rows}
    tries = log.tries
    return {'object': spec.object_spec.get('name'), 'hand': spec.hand, 'selection': spec.selection,
            'candidates': len(chosen),
            'candidates_feasible': sum(1 for v in feasible.values() if v),
            'candidates_total': sum(statuses.values()),
            'candidates_closed': sum(len(rows) for rows in by_pose.values()),
            'orientations': orientations,
            'dropped': drop_summary(statuses, unfeasible, feasible, len(chosen)),
            'clusters': len(tasks),
            'clusters_skipped': len(done), 'tries': tries, 'scores': dict(log.counts),
            'not_valid_share': log.counts['UNKNOWN'] / tries if tries else 0.0,
            'cluster_labels': count_labels(clusters_seen.values()),
            'group_labels': count_labels(groups.values()),
            'elapsed_s': time.perf_counter() - start, 'execution_s': execution_s,
            'sim_s': log.sim_s,
            'sim_per_wall': log.sim_s / execution_s if execution_s > 0 and tries else 0.0,
            'table': str(table), 'bag': None if spec.bag is None else str(spec.bag),
            'engine': engine_summary}


def summary_json(summary):
    """The summary as one JSON line (NaN-free)."""
    return json.dumps(summary, default=float)
