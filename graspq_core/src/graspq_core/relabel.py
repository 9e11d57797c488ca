"""Offline relabelling of recorded tries: new metrics, new clusters, new labels, new predictions.

From a bag of executed tries (``/graspq/experiments``): recompute the ten metrics of every try
from its recorded contacts with new parameters (friction, cone edges), with the hand's joint
geometry rebuilt by forward kinematics from the recorded hand pose and joint values; re-cluster
(cluster = candidate + gravity vector + variant; group = candidate); relabel binary scores into
Robust / Fragile / Futile; re-predict with a model; write a new bag and a try table. The input bag
is only read.
"""

import dataclasses
import os
import threading
from typing import Any

import numpy as np
import pybullet as pb

from graspq_core import constants
from graspq_core.constants import CONE_EDGES, FRICTION
from graspq_core.errors import InputError
from graspq_core.labels import count_labels, record_labels
from graspq_core.metrics.adapters import evaluate_contacts

_LOCAL = threading.local()
#: Hands kept as bodies in the relabelling's pybullet client (least recently used removed first).
MAX_HAND_BODIES = 8


class _HandBodies:
    """One pybullet client per process for the joints of recorded tries (forward kinematics only:
    nothing is stepped), its hand bodies used under a lock. A client per thread cost 20 MiB per
    thread that ever relabelled (a node's executor has several)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.client = None
        self.bodies = None

    def get(self, hand):
        """The body of ``hand`` (made once); call with :attr:`lock` held."""
        from graspq_core.caching import BoundedCache
        from graspq_core.hands.bullet import HandBody
        bodies = self.bodies
        if bodies is None or self.client is None or not pb.isConnected(self.client):
            self.client = pb.connect(pb.DIRECT)
            self.bodies = bodies = BoundedCache(MAX_HAND_BODIES, on_evict=lambda b: pb.removeBody(
                b.body, physicsClientId=b.client))
        return bodies.get(hand.urdf_path, lambda: HandBody(hand, self.client))


_BODIES = _HandBodies()


def _forget_parent_client():
    # a forked child inherits the parent's table (and maybe a held lock), not its client
    global _BODIES
    _BODIES = _HandBodies()


os.register_at_fork(after_in_child=_forget_parent_client)


def joints_in_object_frame(hand, record):
    """The hand's joints (types.Joint, object frame) at the recorded closure of a try.

    The hand base pose in the object frame is true_object_pose^-1 * hand_pose (both recorded in
    the world frame).
    """
    object_from_hand = record.true_object_pose.inverse('object').compose(record.hand_pose) \
        if record.true_object_pose.frame_id == record.hand_pose.frame_id else None
    if object_from_hand is None:
        raise InputError(f'try {record.try_id}: hand and object poses are in different frames')
    names = list(record.joint_names)
    positions = list(record.joint_positions if record.joint_positions is not None else [])
    if len(names) != len(positions):
        raise InputError(f'try {record.try_id}: joint names and positions differ in length')
    bodies = _BODIES
    with bodies.lock:
        body = bodies.get(hand)
        body.place(object_from_hand.position, object_from_hand.quaternion)
        body.reset(dict(zip(names, positions)))
        joints, _ = hand.joint_data(body.body, body.client, body.index)
    return joints


def recompute_metrics(record, friction=FRICTION, cone_edges=CONE_EDGES, pipeline=None,
                      normalizer=None):
    """A copy of ``record`` with its metrics recomputed from its recorded contacts.

    Parameters
    ----------
    record : types.ExperimentalGrasp (contacts in the object frame, joints as indices into
        ``record.joint_names``)
    friction : float > 0, Coulomb coefficient; cone_edges : int >= 3
    pipeline : pipeline.GraspPipeline or None, for cached objects and hands
    """
    if not friction > 0:
        raise InputError(f'friction must be > 0, got {friction}')
    pipeline = pipeline or _default_pipeline()
    obj = pipeline.object(record.object_id, record.variant if record.variant in
                          ('light', 'heavy') else None)
    hand = pipeline.hand(record.hand)
    out = dataclasses.replace(record, metrics={}, metrics_normalized={}, force_closure=False)
    joints = joints_in_object_frame(hand, record) if record.contacts else None
    contacts = [dataclasses.replace(c, joints=_joint_indices(c, record, joints))
                for c in record.contacts]
    result = evaluate_contacts(obj, hand, contacts, joints, friction, cone_edges, normalizer)
    out.metrics, out.metrics_normalized = result.raw, result.normalized
    if not record.contacts:
        return out
    out.force_closure = bool(result.force_closure)
    out.normalization_id = record.normalization_id or 'thesis_p10_p90'
    return out


def _joint_indices(contact, record, joints):
    """The contact's joints as indices into ``joints`` (recorded as indices into the record's
    joint names, or as names)."""
    by_name = {j.name: i for i, j in enumerate(joints or ())}
    chain = []
    for j in contact.joints or ():
        name = record.joint_names[j] if isinstance(j, (int, np.integer)) else str(j)
        if name in by_name:
            chain.append(by_name[name])
    return tuple(chain)


def _default_pipeline():
    from graspq_core.ranking import GraspPipeline
    if getattr(_LOCAL, 'pipeline', None) is None:
        _LOCAL.pipeline = GraspPipeline()
    return _LOCAL.pipeline


def relabel_bag(bag, out_bag, model=None, friction=FRICTION, cone_edges=CONE_EDGES, table=None,
                progress=True):
    """Relabel every try of ``bag`` into a new bag ``out_bag`` and a try table.

    Parameters
    ----------
    bag, out_bag : paths (``out_bag`` must not exist; ``bag`` is not modified)
    model : str or None, model directory for the predictions (None = no predictions)
    table : path of the try table to write (default ``<out_bag>/../<name>_tries.csv``)

    Returns
    -------
    summary : dict (counts, labels before / after, changed scores, paths)
    """
    import sys

    from tqdm import tqdm

    from graspq_core.bags import BagWriter, read_tries
    from graspq_core.datasets_io import try_row, write_tries_csv
    if os.path.abspath(bag) == os.path.abspath(out_bag):
        raise InputError('the output bag must differ from the input bag (it is never modified)')
    if os.path.exists(out_bag):
        raise InputError(f'{out_bag} already exists')
    records = read_tries(bag)
    if not records:
        raise InputError(f'{bag}: no tries on /graspq/experiments')
    old_clusters = record_labels(records, 'cluster_id')
    pipeline = _default_pipeline()
    new = [recompute_metrics(r, friction, cone_edges, pipeline)
           for r in tqdm(records, desc='relabel', unit='try', file=sys.stderr,
                         disable=None if progress else True)]
    # Re-cluster from the recorded conditions (the ids may have been written by another scheme).
    for r in new:
        r.cluster_id = constants.cluster_id(r.candidate_id, r.orientation_id, r.variant)
        r.group_id = constants.group_id(r.candidate_id)
    clusters, groups = record_labels(new, 'cluster_id'), record_labels(new, 'group_id')
    predictions: list[Any] = [None] * len(new)
    if model:
        from graspq_core.learning import load_model
        predictor = load_model(model)
        from graspq_core.closure.features import features_of_record

        def features(r):   # the closure features of the executed grasp, for a model using them
            obj = pipeline.object(r.object_id, r.variant if r.variant in ('light', 'heavy')
                                  else None)
            return features_of_record(obj, pipeline.hand(r.hand), r)
        rows = [{**r.metrics, 'force_closure': r.force_closure, 'object_mass': r.object_mass,
                 'object_volume': r.object_volume, 'gravity_x': r.gravity[0],
                 'gravity_y': r.gravity[1], 'gravity_z': r.gravity[2], **features(r)}
                for r in new]
        from graspq_core.ranking import GraspPipeline
        predictions = GraspPipeline.predict(predictor, rows)
    os.makedirs(os.path.dirname(os.path.abspath(out_bag)), exist_ok=True)
    with BagWriter(out_bag) as writer:
        for r in new:
            writer.write_try(r)
    rows = []
    for r, p in zip(new, predictions):
        row = try_row(r, cluster_label=clusters.get(r.cluster_id, ''),
                      group_label=groups.get(r.group_id, ''))
        if p:
            row.update({'predicted_class': p['class'],
                        'predicted_success': p['success_probability']})
        rows.append(row)
    table = table or os.path.join(os.path.abspath(out_bag) + '_tries.csv')
    write_tries_csv(rows, table)
    changed_fc = sum(a.force_closure != b.force_closure for a, b in zip(records, new))
    return {
        'tries': len(new), 'bag': os.path.abspath(out_bag), 'table': os.path.abspath(table),
        'friction': friction, 'cone_edges': cone_edges, 'model': model or '',
        'clusters': len(clusters), 'groups': len(groups),
        'cluster_labels_before': count_labels(old_clusters.values()),
        'cluster_labels_after': count_labels(clusters.values()),
        'group_labels': count_labels(groups.values()),
        'force_closure_changed': changed_fc,
        'predicted': count_labels(p['class'] for p in predictions if p) if model else {},
    }

