"""The "rank grasps for object" pipeline: generate -> close -> metrics -> predict -> rank.

This is what the ROS nodes call (each node one stage, the ranker all of them) and what the
in-process benchmark measures. Objects and hands are loaded once and cached; a closing has a
pybullet world to itself while it runs (lent by graspq_core.closure.closure_world), so concurrent
requests do not share simulation state.
"""

import math
import numbers
import threading
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np
import pybullet as pb

from graspq_core.caching import SharedPool
from graspq_core.errors import InputError
from graspq_core.metrics.adapters import evaluate_contacts
from graspq_core.types import Pose

if TYPE_CHECKING:
    from graspq_core.candidates import Candidate
    from graspq_core.closure import ClosureResult
    from graspq_core.learning.predictor import GraspSuccessPredictor

#: Idle reachability checkers a pipeline keeps (:meth:`GraspPipeline.reachability`).
MAX_IDLE_CHECKERS = 4


@dataclass
class RankedGrasp:
    """One entry of a ranking: the candidate, its closure, its prediction (dict) and, when the
    ranking checked it, the arm's verdict (:class:`~graspq_core.execution.reachability.Reach`:
    joints at the pre-grasp and grasp poses, ready for the executor)."""

    rank: int
    candidate: object
    closure: object
    prediction: dict
    reach: object = None


def _count(value, name, limit):
    """An integer in [0, limit] (numpy's generators refuse negative seeds with a ValueError)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InputError(f'{name} must be an integer, got {value!r}')
    if not 0 <= int(value) <= limit:
        raise InputError(f'{name} must be in [0, {limit}], got {value}')
    return int(value)


class GraspPipeline:
    """Cached objects and hands, and pooled pybullet clients, for the pipeline's stages."""

    def __init__(self, candidate_params=None, tables=True, jobs=None):
        self.candidate_params = candidate_params
        #: rank from grasp tables (graspq_core.grasp_tables): closures computed once per object,
        #: hand and generator settings, kept on disk; missing ones closed on ``jobs`` cores
        self.tables = tables
        self.jobs = jobs
        self._objects = {}
        self._hands = {}
        self._lock = threading.Lock()
        self._checkers = SharedPool(MAX_IDLE_CHECKERS, on_evict=lambda c: c.close())

    # --- cached inputs --------------------------------------------------------------------------
    def object(self, object_id, variant=None):
        """objects.ObjectModel for a built-in id or a mesh path (cached)."""
        from graspq_core.objects import load_object
        key = (object_id, variant)
        with self._lock:
            if key not in self._objects:
                if not object_id:
                    raise InputError('object_id is empty')
                from graspq_core.candidates import thread_safe_rays
                obj = load_object(object_id, variant=variant)
                thread_safe_rays(obj.mesh)  # the closure's mesh.contains runs in many threads
                self._objects[key] = obj
            return self._objects[key]

    def register_object(self, object_id, obj):
        """Make a user mesh loaded elsewhere available under ``object_id``."""
        from graspq_core.candidates import thread_safe_rays
        thread_safe_rays(obj.mesh)
        with self._lock:
            self._objects[(object_id, None)] = obj

    def register_hand(self, name, hand):
        """Make a hand loaded elsewhere (e.g. under a node's file policy) available as ``name``."""
        with self._lock:
            self._hands[name] = hand

    def hand(self, name):
        from graspq_core.hands import load_hand
        with self._lock:
            if name not in self._hands:
                if not name:
                    raise InputError('hand is empty')
                self._hands[name] = load_hand(name)
            return self._hands[name]

    # --- stages ---------------------------------------------------------------------------------
    def generate(self, object_id: str, hand: str, max_candidates: int = 0, seed: int = 0,
                 object_pose: Pose | None = None, clearance: float = 0.01) -> list['Candidate']:
        """Candidates for an object and hand (thesis 3.4). Returns list[candidates.Candidate].

        See :meth:`generate_counted` for ``object_pose`` and ``clearance``.
        """
        return self.generate_counted(object_id, hand, max_candidates, seed, object_pose,
                                     clearance)[0]

    def generate_counted(self, object_id: str, hand: str, max_candidates: int = 0,
                         seed: int = 0, object_pose: Pose | None = None,
                         clearance: float = 0.01) -> tuple[list['Candidate'], int]:
        """(candidates, n_dropped): candidates for an object and hand, and how many were dropped.

        object_pose : types.Pose or None, the object's pose in a frame whose z is up (world,
            base_link) with the object resting on a support (table) at its lowest point; when
            given, candidates whose open hand would reach below the support + ``clearance`` (m)
            are dropped (the table sampler's own ``support_margin`` instead: its hands are
            that far above the support by construction, so none should be).
        """
        from graspq_core.candidates import generate_candidates
        seed = _count(seed, 'seed', 2 ** 63 - 1)
        max_candidates = _count(max_candidates, 'max_candidates', 2 ** 31 - 1)
        obj, model = self.object(object_id), self.hand(hand)
        orientation_id = None if object_pose is None else \
            self.resting_pose_of(object_id, object_pose)
        params = self.params_for(object_id, max_candidates, orientation_id)
        if self.tables:   # the same candidates, generated once with the table
            candidates = list(self.table(object_id, hand, max_candidates, seed,
                                         orientation_id).candidates)
        else:
            candidates = generate_candidates(obj, model, params, seed=int(seed))
        if object_pose is None:
            return candidates, 0
        if params.sampler == 'table':
            # built support_margin clear of the stable pose's support; the settled resting pose
            # the filter sees is tilted from it by a fraction of a millimetre
            clearance = min(float(clearance), 0.5 * float(params.support_margin))
        keep = self.clear_of_support(obj, model, candidates, object_pose, clearance)
        return [c for c, k in zip(candidates, keep) if k], len(candidates) - sum(keep)

    def clear_of_support(self, obj, hand, candidates, object_pose, clearance=0.01):
        """(n,) bool: the hand in its preshape at the candidate pose stays above the support.

        The support is the horizontal plane through the object's lowest point in
        ``object_pose.frame_id``; each hand link's bounding box must stay ``clearance`` above it.
        """
        from graspq_core.closure import closure_world
        world = object_pose.matrix()
        vertices = np.asarray(obj.mesh.vertices, float)
        support = float((vertices @ world[:3, :3].T + world[:3, 3])[:, 2].min()) + clearance
        # every candidate's world pose at once (Pose.compose, batched: scipy per pose dominated)
        from scipy.spatial.transform import Rotation
        rotations = Rotation.from_quat([c.pose.quaternion for c in candidates]).as_matrix() \
            if candidates else np.zeros((0, 3, 3))
        keep = []
        # a closure world's own hand: every closing restores the world's saved state first
        with closure_world(obj, hand) as closure:
            body, client = closure.mhand, closure.client
            # pybullet places a base by its inertial frame, not the URDF frame of the pose: the
            # Barrett's is 3.7 cm along +z, and the filter saw every hand that much too low
            com = closure.hand_com
            turned = world[:3, :3] @ rotations
            positions = (np.array([c.pose.position for c in candidates]).reshape(-1, 3)
                         @ world[:3, :3].T + world[:3, 3]) + turned @ com[:3, 3]
            quaternions = Rotation.from_matrix(turned @ com[:3, :3]).as_quat() \
                if candidates else np.zeros((0, 4))
            links = range(-1, pb.getNumJoints(body.body, physicsClientId=client))
            for c, position, quaternion in zip(candidates, positions, quaternions):
                body.place(position, quaternion)
                body.reset(body.configuration(c.preshape))
                lowest = min(pb.getAABB(body.body, link, physicsClientId=client)[0][2]
                             for link in links)
                keep.append(lowest >= support)
        return keep  # the closure world restores its resting state before the next closing

    def params_for(self, object_id, max_candidates=0, orientation_id=None):
        """The generator's settings: :attr:`candidate_params` (the table sampler's defaults) with
        the candidate cap, and, for an object resting in stable pose ``orientation_id``, the
        support's normal in the object frame of that pose (``CandidateParams.up``): the table
        sampler builds its hands above that support; the thesis sampler keeps only approaches
        from above or level (without it, 75-97 % of the built-in objects' thesis candidates
        approached from under the table)."""
        from dataclasses import replace as with_fields

        from graspq_core.candidates import CandidateParams, resting_on
        params = self.candidate_params or CandidateParams()
        if max_candidates:
            params = with_fields(params, max_candidates=int(max_candidates))
        return resting_on(params, self.object(object_id), orientation_id)

    def table(self, object_id, hand, max_candidates=0, seed=0, orientation_id=None):
        """The :class:`~graspq_core.grasp_tables.GraspTable` of an object, hand and candidate
        settings (memory, disk, or new); see :meth:`params_for` for ``orientation_id``."""
        from graspq_core.grasp_tables import table_for
        return table_for(self.object(object_id), self.hand(hand), max_candidates, seed,
                         self.params_for(object_id, max_candidates, orientation_id))

    def closures(self, object_id: str, hand: str, candidates: Sequence['Candidate'],
                 max_candidates: int = 0, seed: int = 0, orientation_id: int = 0,
                 table_orientation: int | None = None) -> list['ClosureResult']:
        """Closures of the table's ``candidates`` in resting pose ``orientation_id``: stored ones
        reused, missing ones closed on all cores and stored
        (:func:`graspq_core.grasp_tables.closures`); without tables, :meth:`evaluate`. Returns
        list[closure.ClosureResult] (copies). ``table_orientation``: the resting pose the
        candidates were generated for (:meth:`params_for`; None: unrestricted)."""
        from graspq_core.grasp_tables import closures
        if not self.tables:
            return self.evaluate(object_id, candidates, orientation_id=orientation_id)
        table = self.table(object_id, hand, max_candidates, seed, table_orientation)
        found = closures(table, self.object(object_id), self.hand(hand), candidates,
                         orientation_id, self.jobs)
        return [replace(r, info=dict(r.info)) for r in found]

    def evaluate(self, object_id: str, candidates: Sequence['Candidate'], friction: float = 0.0,
                 orientation_id: int = 0) -> list['ClosureResult']:
        """Close each candidate's hand on the object resting in stable pose ``orientation_id``
        (:func:`graspq_core.closure.close_candidate`). Returns list[closure.ClosureResult].

        With :attr:`tables`, closures are answered from the process's closure cache
        (:mod:`graspq_core.closure.cache`) when it holds the same closing, and kept there.
        ``friction`` (0: the hand's) other than the hand's own re-evaluates the metrics of the
        closed grasp with it; the closure's metrics are those of the hand's friction already.
        """
        from graspq_core.closure import ClosureResult, close_candidate
        from graspq_core.closure.cache import close_cached
        obj = self.object(object_id)
        results = []
        for candidate in candidates:
            try:
                hand = self.hand(candidate.hand)
                result = (close_cached(obj, hand, candidate, orientation_id) if self.tables
                          else close_candidate(obj, hand, candidate, orientation_id))
                if friction and float(friction) != hand.friction and result.status == 'ok':
                    assert result.grasp is not None  # a closure that is 'ok' has its grasp
                    evaluated = evaluate_contacts(obj, hand, result.grasp.contacts,
                                                  result.grasp.joints, friction)
                    result.metrics = None if evaluated.error else evaluated
            except InputError as exc:
                result = ClosureResult('error', None, None, 0, {'message': str(exc)})
            results.append(result)
        return results

    @staticmethod
    def predict(predictor: 'GraspSuccessPredictor',
                feature_rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
        """Predictions for rows of metric values (dicts QA1..QD2 [+ context]).

        Returns list of dict: class, p_robust, p_fragile, p_futile, success_probability.
        """
        if not feature_rows:
            return []
        import pandas as pd
        table = pd.DataFrame(feature_rows)
        out = []
        for p in predictor.predict_grasps(table):
            probs = p['probabilities']
            out.append({'class': p['label'], 'p_robust': probs.get('ROBUST', math.nan),
                        'p_fragile': probs.get('FRAGILE', math.nan),
                        'p_futile': probs.get('FUTILE', math.nan),
                        'success_probability': p['success_probability'],
                        'ranking_score': p.get('ranking_score', p['success_probability'])})
        return out

    def resting_pose_of(self, object_id, object_pose):
        """The index of the stable pose nearest the object's orientation in ``object_pose``
        (types.Pose or None: the most probable one, 0): the resting pose its closures use."""
        from graspq_core.simulation.world import nearest_stable_pose
        if object_pose is None:
            return 0
        return nearest_stable_pose(self.object(object_id), object_pose.matrix())[0]

    def reachability(self, object_id, hand, variant=None):
        """A context manager giving a
        :class:`~graspq_core.execution.reachability.ReachabilityChecker` of an object and hand
        (the executor's arm, table and checks) to the calling thread alone until the block ends.

        Checkers (two pybullet clients each) are kept in the pipeline's pool, at most
        :data:`MAX_IDLE_CHECKERS` idle, and lent to whichever thread asks next: an object and
        hand get as many as were in use at once, not one per thread that ever checked them (the
        ranker node has 24 threads). A check starts from the arm's initial joints and the
        candidate's preshape, so which checker answers does not change the answer.
        """
        from graspq_core.execution.reachability import ReachabilityChecker
        obj, model = self.object(object_id, variant), self.hand(hand)
        return self._checkers.borrow((object_id, variant, model.name),
                                     lambda: ReachabilityChecker(obj, model))

    def reachable(self, object_id: str, hand: str, candidates: Sequence['Candidate'],
                  object_pose: Pose) -> tuple[list['Candidate'], Counter]:
        """The candidates whose pose the executor's arm reaches at ``object_pose`` (world frame of
        the executor; the checks of :meth:`reachability`), and the others counted by reason: the
        ranking checks them before closing, so that the closings go to grasps the arm can carry
        out (the closed-from pose is checked again after the closing)."""
        kept: list[Candidate] = []
        dropped: Counter = Counter()
        if not candidates:
            return kept, dropped
        world = object_pose.matrix()
        with self.reachability(object_id, hand) as checker:
            for c in candidates:
                reason = checker.check(c, world).reason
                if reason == 'ok':
                    kept.append(c)
                else:
                    dropped[reason] += 1
        return kept, dropped

    def rank(self, object_id: str, hand: str, predictor: 'GraspSuccessPredictor', max_grasps: int,
             min_success_probability: float = 0.0, max_candidates: int = 0, seed: int = 0,
             object_pose: Pose | None = None, object_mass: float | None = None,
             reachable_only: bool = True) -> tuple[list['RankedGrasp'], int, int]:
        """Generate, close, predict and sort by predicted success (highest first).

        See :meth:`rank_detailed`; returns (list[RankedGrasp], n_candidates, n_evaluated).
        """
        result = self.rank_detailed(object_id, hand, predictor, max_grasps,
                                    min_success_probability, max_candidates, seed, object_pose,
                                    object_mass, reachable_only)
        return result.ranked, result.n_candidates, result.n_evaluated

    def rank_detailed(self, object_id: str, hand: str, predictor: 'GraspSuccessPredictor',
                      max_grasps: int, min_success_probability: float = 0.0,
                      max_candidates: int = 0, seed: int = 0, object_pose: Pose | None = None,
                      object_mass: float | None = None,
                      reachable_only: bool = True) -> 'Ranking':
        """Generate, close, keep what the arm can execute, predict and sort by predicted success.

        Parameters
        ----------
        object_pose : types.Pose or None, the object's pose in the executor's world frame (z up,
            resting on the table); drops candidates reaching below the table and, with
            ``reachable_only``, those the arm cannot execute there (IK of the pre-grasp, grasp
            and lifted poses, robot clear of the table: step 3 of the protocol without noise)
        object_mass : float or None, kg (None: the object's own, from the library or its
            density); with the object pose it gives the model's context (mass, volume, gravity
            in the object frame)
        reachable_only : bool

        Returns
        -------
        Ranking
        """
        if max_grasps <= 0:
            raise InputError(f'max_grasps must be > 0, got {max_grasps}')
        if not 0.0 <= min_success_probability <= 1.0:
            raise InputError('min_success_probability must be in [0, 1]')
        if object_mass is not None and not (math.isfinite(object_mass) and object_mass > 0):
            raise InputError(f'object mass must be a positive number of kg, got {object_mass}')
        candidates, below = self.generate_counted(object_id, hand, max_candidates, seed,
                                                  object_pose)
        dropped = Counter({'below_support': below} if below else {})
        orientation_id = self.resting_pose_of(object_id, object_pose)
        n_candidates = len(candidates)
        if object_pose is not None and reachable_only:
            candidates, refused = self.reachable(object_id, hand, candidates, object_pose)
            dropped.update(refused)
        closures = self.closures(object_id, hand, candidates, max_candidates, seed,
                                 orientation_id,
                                 None if object_pose is None else orientation_id)
        usable = []
        for c, r in zip(candidates, closures):
            if r.status != 'ok' or r.metrics is None:
                dropped[r.status if r.status != 'ok' else 'no_metrics'] += 1
                continue
            usable.append((executable(c, r), r, r.metrics))
        obj = self.object(object_id)
        context = ranking_context(obj, object_pose, object_mass)
        gravity = np.array([context['gravity_x'], context['gravity_y'], context['gravity_z']])
        model = self.hand(hand)
        rows = [feature_row(obj, model, r, context, gravity) for _, r, _ in usable]
        predictions = self.predict(predictor, rows)
        order = ranked_order(predictions, [m.raw['QC1'] for _, _, m in usable])
        # the arm's checks cost more than the rest of a table lookup: they run in predicted order
        # (predictions do not depend on them) until max_grasps reachable grasps are found
        ranked: list[Any] = []
        unreachable = 0
        for i in order:
            if predictions[i]['success_probability'] < min_success_probability:
                dropped['below_min_success'] += 1
                continue
            if len(ranked) >= max_grasps:
                break
            c, r, _ = usable[i]
            reach = None
            if object_pose is not None and reachable_only:
                with self.reachability(object_id, hand) as checker:
                    reach = checker.check(c, object_pose.matrix())
                if reach.reason != 'ok':
                    dropped[reach.reason] += 1
                    unreachable += 1
                    continue
            ranked.append(RankedGrasp(len(ranked) + 1, c, r, predictions[i], reach))
        # what rebuilds each handed-out id for `graspq render`, whatever generated it
        from graspq_core.candidate_registry import remember_ranking
        remember_ranking(object_id, hand, candidates, ranked, orientation_id)
        return Ranking(ranked, n_candidates, len(usable) - unreachable, dict(dropped), context)


def feature_row(obj, hand, closure, context, gravity):
    """The model's input of one closure: the ten metrics, force closure, the closure features
    (:mod:`graspq_core.closure.features`) and the ranking's context."""
    from graspq_core.closure.features import features_of_closure
    metrics = closure.metrics
    return {**metrics.raw, 'force_closure': metrics.force_closure,
            **features_of_closure(obj, hand, closure, gravity), **context}


def ranked_order(predictions, qc1):
    """Indices of ``predictions`` best first: by calibrated success probability, then the
    model's own continuous score (which an isotonic calibration's steps tie), then QC1; never
    by generation order."""
    def key(i):
        p = predictions[i]
        return (-p['success_probability'], -p.get('ranking_score', 0.0),
                -np.nan_to_num(qc1[i], nan=-1.0))
    return sorted(range(len(predictions)), key=key)


def executable(candidate, closure):
    """The candidate as its closure closed it: the closure approaches from behind until the hand
    touches and backs off by the standoff, so the pose it closed from (``closure.grasp.hand_pose``,
    object frame) is the one whose metrics the ranking predicts from, hence the one to check for
    reachability and to execute."""
    grasp = closure.grasp
    if grasp is None or grasp.hand_pose is None:
        return candidate
    return replace(candidate, pose=grasp.hand_pose)


def ranking_gravity(object_pose=None):
    """(3,) float, unit: gravity in the object frame of ``object_pose`` (types.Pose in a z-up
    frame), straight down the object frame's -z when no pose is given."""
    from graspq_core.simulation.world import gravity_in_object
    if object_pose is None:
        return np.array([0.0, 0.0, -1.0])
    return gravity_in_object(object_pose.matrix())


def ranking_context(obj, object_pose=None, object_mass=None):
    """The model's context features of a ranking (thesis QMOG): object mass (kg), volume (m^3)
    and the gravity direction in the object frame (:func:`ranking_gravity`)."""
    gravity = ranking_gravity(object_pose)
    return {'object_mass': float(obj.mass if object_mass is None else object_mass),
            'object_volume': float(obj.volume),
            'gravity_x': float(gravity[0]), 'gravity_y': float(gravity[1]),
            'gravity_z': float(gravity[2])}


@dataclass
class Ranking:
    """The answer of :meth:`GraspPipeline.rank_detailed`.

    ranked : list of RankedGrasp, best first
    n_candidates : int, generated (after the support filter)
    n_evaluated : int, closed with metrics, less those found unreachable (the arm's checks run
        in predicted order until ``max_grasps`` are ranked; lower ones are not checked)
    dropped : dict reason -> count: 'below_support', 'in_collision', 'no_contact', 'error',
        'no_metrics', 'ik_failed', 'table_collision', 'below_min_success'
    context : dict, the context features given to the model
    """

    ranked: list
    n_candidates: int
    n_evaluated: int
    dropped: dict
    context: dict
