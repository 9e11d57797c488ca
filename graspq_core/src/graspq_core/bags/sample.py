"""Synthetic but well-formed tries and streams, for tests and examples (never real results)."""

import math
import zlib

import numpy as np
from scipy.spatial.transform import Rotation

from graspq_core.bags.writer import TryStream
from graspq_core.constants import METRIC_NAMES
from graspq_core.types import Contact, ExperimentalGrasp, Pose

BARRETT_JOINTS = ('bh_j11_joint', 'bh_j12_joint', 'bh_j22_joint', 'bh_j32_joint',
                  'bh_j13_joint', 'bh_j23_joint', 'bh_j33_joint', 'bh_j21_joint')
TRY_SECONDS = 15.0


def _pose(rng, frame_id, centre, spread):
    q = Rotation.random(random_state=rng).as_quat()
    return Pose(np.asarray(centre, dtype=float) + rng.uniform(-spread, spread, 3), q, frame_id)


def sample_try(index, seed=0):
    """One synthetic :class:`ExperimentalGrasp`; the same (index, seed) gives the same record.

    Try ``index`` ends at ``(index + 1) * 15`` simulation seconds; some metrics are NaN; scores
    cycle SUCCESS, FAIL, UNKNOWN.
    """
    rng = np.random.default_rng([seed, index])
    cluster, t = divmod(index, 3)
    score = ('SUCCESS', 'FAIL', 'UNKNOWN')[index % 3]
    true_pose = _pose(rng, 'world', (0.6, 0.0, 0.05), 0.02)
    estimated = Pose(true_pose.position + rng.normal(0, 0.003, 3),
                     (Rotation.from_quat(true_pose.quaternion)
                      * Rotation.from_rotvec(rng.normal(0, 0.02, 3))).as_quat(), 'world')
    n_contacts = int(rng.integers(2, 5)) if score != 'UNKNOWN' else 0
    contacts = []
    for k in range(n_contacts):
        normal = rng.normal(size=3)
        normal /= np.linalg.norm(normal)
        contacts.append(Contact(point=rng.uniform(-0.04, 0.04, 3), normal=normal,
                                link=f'bh_finger_{k % 3 + 1}3_link', joints=(k % 3 + 1, 4 + k % 3),
                                force=float(rng.uniform(0, 5))))
    metrics = {n: float(rng.uniform(0, 1)) for n in METRIC_NAMES}
    metrics['QB3'] = math.nan  # e.g. undefined with fewer than three contacts
    normalized = {n: (math.nan if math.isnan(v) else float(np.clip(v * 1.3, 0, 1)))
                  for n, v in metrics.items()}
    gravity = rng.normal(size=3)
    return ExperimentalGrasp(
        try_id=f'sample-c{cluster:03d}-t{t}', candidate_id=f'sample-c{cluster:03d}',
        cluster_id=f'sample-c{cluster:03d}-o0-light', group_id=f'sample-c{cluster:03d}',
        try_index=t, object_id='box', variant='light', hand='barrett',
        object_mass=float(rng.uniform(0.1, 0.9)), object_volume=float(rng.uniform(1e-4, 2e-3)),
        orientation_id=int(index % 2), gravity=gravity / np.linalg.norm(gravity),
        estimated_object_pose=estimated, true_object_pose=true_pose,
        hand_pose=_pose(rng, 'world', (0.6, 0.0, 0.2), 0.05),
        joint_names=BARRETT_JOINTS, joint_positions=rng.uniform(0, 1.5, len(BARRETT_JOINTS)),
        contacts=contacts, metrics=metrics, metrics_normalized=normalized,
        normalization_id='thesis', force_closure=bool(index % 2 == 0), score=score,
        reason={'SUCCESS': 'ok', 'FAIL': 'dropped_on_hold', 'UNKNOWN': 'ik_failed'}[score],
        last_step={'SUCCESS': 'RETURN', 'FAIL': 'HOLD', 'UNKNOWN': 'CHECK_FEASIBLE'}[score],
        lift_height=0.15 if score == 'SUCCESS' else 0.0,
        hold_time=3.0 if score == 'SUCCESS' else float(rng.uniform(0, 3)),
        stamp=(index + 1) * TRY_SECONDS)


def sample_stream(record, rate=10.0):
    """A :class:`TryStream` for a sample try: the 15 s before ``record.stamp`` at ``rate`` Hz."""
    n = int(TRY_SECONDS * rate)
    times = record.stamp - TRY_SECONDS + np.arange(n) / rate
    rng = np.random.default_rng(zlib.crc32(record.try_id.encode()))
    true = record.true_object_pose
    tracked = [(float(t), Pose(true.position + rng.normal(0, 0.003, 3), true.quaternion,
                               true.frame_id)) for t in times]
    hand = [(float(t), Pose(record.hand_pose.position + np.array([0, 0, 0.1 * (1 - k / n)]),
                            record.hand_pose.quaternion, record.hand_pose.frame_id))
            for k, t in enumerate(times)]
    final = np.zeros(len(record.joint_names)) if record.joint_positions is None \
        else record.joint_positions
    joints = [(float(t), record.joint_names, final * min(1.0, 2 * k / n))
              for k, t in enumerate(times)]
    return TryStream(tracked_poses=tracked, true_object_poses=[(float(t), true) for t in times],
                     hand_poses=hand, joint_states=joints)


def write_sample_bag(path, n_tries=4, seed=0, streams=True, **writer_kwargs):
    """Write ``n_tries`` sample tries (with streams) to a new bag; returns the records."""
    from graspq_core.bags.writer import BagWriter

    records = [sample_try(i, seed) for i in range(n_tries)]
    table = Pose(np.array([0.6, 0.0, -0.01]), np.array([0.0, 0.0, 0.0, 1.0]), 'world')
    writer_kwargs.setdefault('static_transforms', [('world', 'table', table)])
    with BagWriter(path, **writer_kwargs) as writer:
        for r in records:
            writer.write_try(r, sample_stream(r) if streams else None)
    return records
