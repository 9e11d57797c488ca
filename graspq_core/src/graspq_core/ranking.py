"""The "rank grasps for object" pipeline: generate -> close -> metrics -> predict -> rank.

This is what the ROS nodes call (each node one stage, the ranker all of them) and what the
in-process benchmark measures. Objects and hands are loaded once and cached; each thread closes
hands in its own pybullet client, so concurrent requests do not share simulation state.
"""

import math
import threading
from dataclasses import dataclass

import numpy as np
import pybullet as pb

from graspq_core.errors import InputError
from graspq_core.metrics.adapters import evaluate_contacts


@dataclass
class RankedGrasp:
    """One entry of a ranking: the candidate, its closure and its prediction (dict)."""

    rank: int
    candidate: object
    closure: object
    prediction: dict


class GraspPipeline:
    """Cached objects, hands and per-thread pybullet clients for the pipeline's stages."""

    def __init__(self, candidate_params=None):
        self.candidate_params = candidate_params
        self._objects = {}
        self._hands = {}
        self._lock = threading.Lock()
        self._local = threading.local()

    # --- cached inputs --------------------------------------------------------------------------
    def object(self, object_id, variant=None):
        """objects.ObjectModel for a built-in id or a mesh path (cached)."""
        from graspq_core.objects import load_object
        key = (object_id, variant)
        with self._lock:
            if key not in self._objects:
                if not object_id:
                    raise InputError('object_id is empty')
                self._objects[key] = load_object(object_id, variant=variant)
            return self._objects[key]

    def register_object(self, object_id, obj):
        """Make a user mesh loaded elsewhere available under ``object_id``."""
        with self._lock:
            self._objects[(object_id, None)] = obj

    def hand(self, name):
        from graspq_core.hands import load_hand
        with self._lock:
            if name not in self._hands:
                if not name:
                    raise InputError('hand is empty')
                self._hands[name] = load_hand(name)
            return self._hands[name]

    def _client(self):
        client = getattr(self._local, 'client', None)
        if client is None or not pb.isConnected(client):
            client = pb.connect(pb.DIRECT)
            self._local.client = client
            self._local.bodies = {}   # bodies of an earlier client are gone
        return client

    # --- stages ---------------------------------------------------------------------------------
    def generate(self, object_id, hand, max_candidates=0, seed=0, object_pose=None,
                 clearance=0.01):
        """Candidates for an object and hand (thesis 3.4). Returns list[candidates.Candidate].

        See :meth:`generate_counted` for ``object_pose`` and ``clearance``.
        """
        return self.generate_counted(object_id, hand, max_candidates, seed, object_pose,
                                     clearance)[0]

    def generate_counted(self, object_id, hand, max_candidates=0, seed=0, object_pose=None,
                         clearance=0.01):
        """(candidates, n_dropped): candidates for an object and hand, and how many were dropped.

        object_pose : types.Pose or None, the object's pose in a frame whose z is up (world,
            base_link) with the object resting on a support (table) at its lowest point; when
            given, candidates whose open hand would reach below the support + ``clearance`` (m)
            are dropped.
        """
        from graspq_core.candidates import CandidateParams, generate_candidates
        obj, model = self.object(object_id), self.hand(hand)
        params = self.candidate_params or CandidateParams()
        if max_candidates:
            params = CandidateParams(**{**params.__dict__, 'max_candidates': int(max_candidates)})
        candidates = generate_candidates(obj, model, params, seed=int(seed))
        if object_pose is None:
            return candidates, 0
        keep = self.clear_of_support(obj, model, candidates, object_pose, clearance)
        return [c for c, k in zip(candidates, keep) if k], len(candidates) - sum(keep)

    def clear_of_support(self, obj, hand, candidates, object_pose, clearance=0.01):
        """(n,) bool: the hand in its preshape at the candidate pose stays above the support.

        The support is the horizontal plane through the object's lowest point in
        ``object_pose.frame_id``; each hand link's bounding box must stay ``clearance`` above it.
        """
        from graspq_core.hands.bullet import HandBody
        client = self._client()
        bodies = self._local.bodies
        if hand.name not in bodies:
            bodies[hand.name] = HandBody(hand, client)
        body = bodies[hand.name]
        world = object_pose.matrix()
        vertices = np.asarray(obj.mesh.vertices, float)
        support = float((vertices @ world[:3, :3].T + world[:3, 3])[:, 2].min()) + clearance
        links = range(-1, pb.getNumJoints(body.body, physicsClientId=client))
        keep = []
        for c in candidates:
            pose = object_pose.compose(c.pose)
            body.place(pose.position, pose.quaternion)
            body.reset({**hand.preshapes[0], **(c.preshape or {})})
            lowest = min(pb.getAABB(body.body, link, physicsClientId=client)[0][2]
                         for link in links)
            keep.append(lowest >= support)
        body.place((0.0, -50.0, 50.0), (0.0, 0.0, 0.0, 1.0))  # out of the closure scene's way
        return keep

    def evaluate(self, object_id, candidates, friction=0.0):
        """Close each candidate's hand on the fixed object. Returns list[closure.ClosureResult]."""
        from graspq_core.closure import ClosureResult, close_candidate
        obj = self.object(object_id)
        client = self._client()
        results = []
        for candidate in candidates:
            try:
                hand = self.hand(candidate.hand)
                result = close_candidate(obj, hand, candidate, client=client)
                if friction and result.status == 'ok':
                    evaluated = evaluate_contacts(obj, hand, result.grasp.contacts,
                                                  result.grasp.joints, friction)
                    result.metrics = None if evaluated.error else evaluated
            except InputError as exc:
                result = ClosureResult('error', None, None, 0, {'message': str(exc)})
            results.append(result)
        return results

    @staticmethod
    def predict(predictor, feature_rows):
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
                        'success_probability': p['success_probability']})
        return out

    def rank(self, object_id, hand, predictor, max_grasps, min_success_probability=0.0,
             max_candidates=0, seed=0, object_pose=None):
        """Generate, close, predict and sort by predicted success (highest first).

        object_pose : types.Pose or None, drops candidates reaching below the table (see
            :meth:`generate_counted`)

        Returns (list[RankedGrasp], n_candidates, n_evaluated). Grasps whose closure failed
        (in collision, no contact) are not ranked.
        """
        if max_grasps <= 0:
            raise InputError(f'max_grasps must be > 0, got {max_grasps}')
        if not 0.0 <= min_success_probability <= 1.0:
            raise InputError('min_success_probability must be in [0, 1]')
        candidates = self.generate(object_id, hand, max_candidates, seed, object_pose)
        closures = self.evaluate(object_id, candidates)
        usable = [(c, r) for c, r in zip(candidates, closures)
                  if r.status == 'ok' and r.metrics is not None]
        rows = [{**r.metrics.raw, 'force_closure': r.metrics.force_closure} for _, r in usable]
        predictions = self.predict(predictor, rows)
        order = sorted(range(len(usable)), key=lambda i: -predictions[i]['success_probability'])
        ranked = []
        for i in order:
            if predictions[i]['success_probability'] < min_success_probability:
                continue
            c, r = usable[i]
            ranked.append(RankedGrasp(len(ranked) + 1, c, r, predictions[i]))
            if len(ranked) >= max_grasps:
                break
        return ranked, len(candidates), len(usable)
