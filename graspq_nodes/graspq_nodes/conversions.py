"""The one module that knows both ROS messages and graspq_core types.

Everything the nodes receive is converted here into core types (and validated: NaN, frames,
non-unit quaternions), everything they send is built here from core results.
"""

import math

from geometry_msgs.msg import Point, PoseStamped, Vector3
from graspq_msgs.msg import (Contact as ContactMsg, ExperimentalGrasp as ExperimentalGraspMsg,
                             GraspCandidate as GraspCandidateMsg, GraspClass, GraspEvaluation,
                             GraspOutcome, GraspPrediction, ProtocolStep, QualityMetrics)
import numpy as np
from sensor_msgs.msg import JointState

from graspq_core.constants import GRASP_CLASSES, METRIC_NAMES, PROTOCOL_STEPS, SCORES
from graspq_core.errors import InputError
from graspq_core.types import Contact, ExperimentalGrasp, Pose

#: |q| - 1 of a quaternion normalised in float64 (a few ulps): such a quaternion is used as sent
UNIT_ROUNDING = 1e-12

CLOSURE_STATUS = {'ok': GraspEvaluation.CLOSURE_OK,
                  'in_collision': GraspEvaluation.CLOSURE_IN_COLLISION,
                  'no_contact': GraspEvaluation.CLOSURE_NO_CONTACT,
                  'error': GraspEvaluation.CLOSURE_ERROR}


# --- poses and vectors -------------------------------------------------------------------------

def pose_to_msg(pose, stamp=None):
    """types.Pose -> geometry_msgs/PoseStamped (frame_id from the pose)."""
    msg = PoseStamped()
    msg.header.frame_id = pose.frame_id or ''
    if stamp is not None:
        msg.header.stamp = stamp
    p, q = np.asarray(pose.position, float), np.asarray(pose.quaternion, float)
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = (float(v) for v in p)
    (msg.pose.orientation.x, msg.pose.orientation.y,
     msg.pose.orientation.z, msg.pose.orientation.w) = (float(v) for v in q)
    return msg


def pose_from_msg(msg, default_frame=None):
    """geometry_msgs/PoseStamped -> types.Pose; rejects NaN and non-unit quaternions."""
    frame = msg.header.frame_id or default_frame
    if not frame:
        raise InputError('pose has an empty header.frame_id')
    p = np.array([msg.pose.position.x, msg.pose.position.y, msg.pose.position.z])
    o = msg.pose.orientation
    q = np.array([o.x, o.y, o.z, o.w])
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(q))):
        raise InputError('pose contains NaN or infinite values')
    norm = float(np.linalg.norm(q))
    if not math.isclose(norm, 1.0, abs_tol=1e-3):
        raise InputError(f'pose quaternion is not normalised (|q| = {norm:.6g})')
    # a quaternion that is unit to rounding is kept bit for bit: divided by its norm, its last
    # bits moved, and a closing from the candidate differed from the sender's by 1e-5
    return Pose(p, q if abs(norm - 1.0) <= UNIT_ROUNDING else q / norm, frame)


def point_msg(v):
    return Point(x=float(v[0]), y=float(v[1]), z=float(v[2]))


def vector_msg(v):
    return Vector3(x=float(v[0]), y=float(v[1]), z=float(v[2]))


def vec(msg):
    return np.array([msg.x, msg.y, msg.z], dtype=float)


def joint_state_msg(names, positions, stamp=None):
    msg = JointState()
    if stamp is not None:
        msg.header.stamp = stamp
    msg.name = [str(n) for n in names]
    msg.position = [float(v) for v in (positions if positions is not None else [])]
    return msg


# --- candidates ---------------------------------------------------------------------------------

def candidate_to_msg(candidate):
    """candidates.Candidate -> graspq_msgs/GraspCandidate (hand pose in the candidate's frame)."""
    msg = GraspCandidateMsg(id=candidate.id, object_id=candidate.object_id, hand=candidate.hand,
                            preshape_index=int(candidate.preshape_index) % 2 ** 32)
    msg.hand_pose = pose_to_msg(candidate.pose)
    msg.preshape = joint_state_msg(list(candidate.preshape), list(candidate.preshape.values()))
    a = candidate.approach or {}
    if 'surface_point' in a:
        msg.surface_point = point_msg(a['surface_point'])
    if 'surface_normal' in a:
        msg.surface_normal = vector_msg(a['surface_normal'])
    if 'direction' in a:
        msg.approach_direction = vector_msg(a['direction'])
    msg.alpha = float(a.get('alpha', 0.0))
    msg.standoff = float(a.get('standoff', 0.0))
    msg.roll = float(a.get('roll', 0.0))
    msg.support_margin = float(a.get('support_margin', 0.0) or 0.0)
    return msg


def candidate_from_msg(msg):
    """graspq_msgs/GraspCandidate -> candidates.Candidate (validated)."""
    from graspq_core.candidates import Candidate
    if not msg.id:
        raise InputError('candidate has an empty id')
    if len(msg.preshape.name) != len(msg.preshape.position):
        raise InputError(f'candidate {msg.id}: preshape names and positions differ in length')
    preshape = dict(zip(msg.preshape.name, (float(v) for v in msg.preshape.position)))
    approach = {'surface_point': vec(msg.surface_point), 'surface_normal': vec(msg.surface_normal),
                'direction': vec(msg.approach_direction), 'alpha': msg.alpha,
                'standoff': msg.standoff, 'roll': msg.roll,
                'support_margin': msg.support_margin}
    index = int(msg.preshape_index)
    return Candidate(id=msg.id, object_id=msg.object_id, hand=msg.hand,
                     pose=pose_from_msg(msg.hand_pose, default_frame='object'),
                     preshape=preshape, preshape_index=index if index < 2 ** 31 else -1,
                     approach=approach)


# --- contacts and metrics -----------------------------------------------------------------------

def contacts_to_msg(contacts, joint_names=()):
    """list[types.Contact] -> list[graspq_msgs/Contact]; joint indices become joint names."""
    out = []
    for c in contacts:
        names = [joint_names[j] if isinstance(j, (int, np.integer)) and j < len(joint_names)
                 else str(j) for j in (c.joints or ())]
        out.append(ContactMsg(point=point_msg(c.point), normal=vector_msg(c.normal),
                              link=c.link or '', joints=names, force=float(c.force or 0.0)))
    return out


def contacts_from_msg(msgs):
    """list[graspq_msgs/Contact] -> list[types.Contact] (joints as names)."""
    contacts = []
    for m in msgs:
        point, normal = vec(m.point), vec(m.normal)
        if not (np.all(np.isfinite(point)) and np.all(np.isfinite(normal))):
            raise InputError('contact with NaN point or normal')
        contacts.append(Contact(point, normal, m.link, tuple(m.joints), m.force))
    return contacts


def metrics_to_msg(raw, normalized=None, force_closure=False, normalization_id=''):
    """Dicts metric name -> value -> graspq_msgs/QualityMetrics (NaN for missing)."""
    msg = QualityMetrics(force_closure=bool(force_closure), normalization_id=normalization_id)
    normalized = normalized or {}
    for name in METRIC_NAMES:
        value = raw.get(name) if raw else None
        setattr(msg, name.lower(), float('nan') if value is None else float(value))
        nvalue = normalized.get(name)
        setattr(msg, name.lower() + '_normalized',
                float('nan') if nvalue is None else float(nvalue))
    return msg


def metrics_from_msg(msg):
    """graspq_msgs/QualityMetrics -> (raw dict, normalized dict, force_closure)."""
    raw = {n: getattr(msg, n.lower()) for n in METRIC_NAMES}
    normalized = {n: getattr(msg, n.lower() + '_normalized') for n in METRIC_NAMES}
    return raw, normalized, bool(msg.force_closure)


def metric_result_to_msg(result, normalization_id='thesis_p10_p90'):
    if result is None:
        return metrics_to_msg({}, {}, False, '')
    return metrics_to_msg(result.raw, result.normalized, result.force_closure, normalization_id)


# --- evaluations and predictions ----------------------------------------------------------------

def evaluation_to_msg(candidate_msg, closure, stamp=None, frame_id='object', features=None):
    """A candidate message and a closure.ClosureResult -> graspq_msgs/GraspEvaluation
    (``features``: dict name -> value, the closure features)."""
    msg = GraspEvaluation(candidate=candidate_msg)
    msg.header.frame_id = frame_id
    if stamp is not None:
        msg.header.stamp = stamp
    msg.closure_status = CLOSURE_STATUS.get(closure.status, GraspEvaluation.CLOSURE_ERROR)
    msg.message = (str(closure.info.get('message', closure.status)) if closure.info
                   else closure.status)
    grasp = closure.grasp
    if grasp is not None and grasp.hand_pose is not None:
        # closure approaches until touch and backs off by the standoff: the pose the hand really
        # closed from is the candidate to execute
        msg.candidate.hand_pose = pose_to_msg(grasp.hand_pose, candidate_msg.hand_pose.header.stamp)
    if grasp is not None:
        names = tuple(grasp.joint_names or ())
        msg.contacts = contacts_to_msg(grasp.contacts, [j.name for j in grasp.joints] or names)
        msg.joints = joint_state_msg(names, grasp.joint_positions, stamp)
    msg.metrics = metric_result_to_msg(closure.metrics)
    if features:
        msg.feature_names = list(features)
        msg.feature_values = [float(v) for v in features.values()]
    return msg


def error_evaluation(candidate_msg, message):
    msg = GraspEvaluation(candidate=candidate_msg, closure_status=GraspEvaluation.CLOSURE_ERROR,
                          message=message)
    msg.metrics = metrics_to_msg({}, {}, False, '')
    return msg


def evaluation_features(msg):
    """graspq_msgs/GraspEvaluation -> dict of raw metrics + force_closure (predictor input)."""
    raw, _, fc = metrics_from_msg(msg.metrics)
    raw['force_closure'] = fc
    if len(msg.feature_names) != len(msg.feature_values):
        raise InputError('evaluation feature_names and feature_values differ in length')
    raw.update(zip(msg.feature_names, (float(v) for v in msg.feature_values)))
    return raw


def prediction_to_msg(candidate_id, prediction, model_id):
    """A predictor output row (dict) -> graspq_msgs/GraspPrediction."""
    cls = prediction.get('class', 'UNLABELED')
    return GraspPrediction(
        candidate_id=candidate_id,
        grasp_class=GraspClass(value=GRASP_CLASSES.index(cls) if cls in GRASP_CLASSES else 0),
        p_robust=float(prediction.get('p_robust', float('nan'))),
        p_fragile=float(prediction.get('p_fragile', float('nan'))),
        p_futile=float(prediction.get('p_futile', float('nan'))),
        success_probability=float(prediction.get('success_probability', float('nan'))),
        ranking_score=float(prediction.get('ranking_score', prediction.get(
            'success_probability', float('nan')))),
        model_id=model_id)


# --- executed tries -----------------------------------------------------------------------------

def experimental_grasp_to_msg(record, stamp=None):
    """types.ExperimentalGrasp -> graspq_msgs/ExperimentalGrasp."""
    msg = ExperimentalGraspMsg(
        try_id=record.try_id, candidate_id=record.candidate_id, cluster_id=record.cluster_id,
        group_id=record.group_id, try_index=int(record.try_index), object_id=record.object_id,
        variant=record.variant, hand=record.hand, object_mass=float(record.object_mass),
        object_volume=float(record.object_volume), orientation_id=int(record.orientation_id),
        reason=record.reason, lift_height=float(record.lift_height),
        hold_time=float(record.hold_time))
    msg.header.frame_id = 'world'
    if stamp is not None:
        msg.header.stamp = stamp
    msg.gravity = vector_msg(record.gravity)
    msg.estimated_object_pose = pose_to_msg(record.estimated_object_pose, stamp)
    msg.true_object_pose = pose_to_msg(record.true_object_pose, stamp)
    msg.hand_pose = pose_to_msg(record.hand_pose, stamp)
    msg.joints = joint_state_msg(record.joint_names, record.joint_positions, stamp)
    msg.contacts = contacts_to_msg(record.contacts, tuple(record.joint_names))
    msg.metrics = metrics_to_msg(record.metrics, record.metrics_normalized, record.force_closure,
                                 record.normalization_id)
    msg.score = GraspOutcome(value=SCORES.index(record.score))
    msg.last_step = ProtocolStep(value=PROTOCOL_STEPS.index(record.last_step))
    return msg


def experimental_grasp_from_msg(msg):
    """graspq_msgs/ExperimentalGrasp -> types.ExperimentalGrasp."""
    raw, normalized, fc = metrics_from_msg(msg.metrics)
    return ExperimentalGrasp(
        try_id=msg.try_id, candidate_id=msg.candidate_id, cluster_id=msg.cluster_id,
        group_id=msg.group_id, try_index=msg.try_index, object_id=msg.object_id,
        variant=msg.variant, hand=msg.hand, object_mass=msg.object_mass,
        object_volume=msg.object_volume, orientation_id=msg.orientation_id,
        gravity=vec(msg.gravity),
        estimated_object_pose=pose_from_msg(msg.estimated_object_pose, 'world'),
        true_object_pose=pose_from_msg(msg.true_object_pose, 'world'),
        hand_pose=pose_from_msg(msg.hand_pose, 'world'),
        joint_names=tuple(msg.joints.name), joint_positions=np.array(msg.joints.position),
        contacts=contacts_from_msg(msg.contacts), metrics=raw, metrics_normalized=normalized,
        normalization_id=msg.metrics.normalization_id, force_closure=fc,
        score=SCORES[msg.score.value], reason=msg.reason,
        last_step=PROTOCOL_STEPS[msg.last_step.value], lift_height=msg.lift_height,
        hold_time=msg.hold_time)
