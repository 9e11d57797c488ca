"""Conversions between :class:`graspq_core.types.ExperimentalGrasp` and its ROS message.

:func:`to_dict` gives the nested dict of ``graspq_msgs/msg/ExperimentalGrasp`` (what
``mcap_ros2`` writers and ``rosidl_runtime_py.set_message_fields`` accept), :func:`to_message` the
rosbags typestore object, and :func:`from_message` reads any object with the message's attributes
(rosbags, ``mcap_ros2`` and rclpy messages alike).

Conventions: times are float seconds in the record and ``builtin_interfaces/Time`` in the message
(rounded to the nanosecond); contact joints are indices into ``record.joint_names`` in the record
and joint names in the message (the decimal index when the name list does not hold it).
"""

import math
from typing import Any

import numpy as np

from graspq_core.errors import InputError
from graspq_core.constants import METRIC_NAMES, PROTOCOL_STEPS, SCORES
from graspq_core.types import Contact, ExperimentalGrasp, Pose

EXPERIMENTAL_GRASP = 'graspq_msgs/msg/ExperimentalGrasp'


def seconds_to_ns(seconds):
    """Float seconds -> int nanoseconds (rounded); negative or non-finite raise InputError."""
    seconds = float(seconds)
    if not math.isfinite(seconds) or seconds < 0:
        raise InputError(f'time must be a finite number of seconds >= 0, got {seconds}')
    return int(round(seconds * 1e9))


def time_dict(seconds):
    """``builtin_interfaces/Time`` dict of a time in float seconds."""
    sec, nanosec = divmod(seconds_to_ns(seconds), 1_000_000_000)
    return {'sec': sec, 'nanosec': nanosec}


def time_seconds(stamp):
    """Float seconds of a ``builtin_interfaces/Time`` object."""
    return (int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)) / 1e9


def pose_dict(pose):
    """``geometry_msgs/Pose`` dict of a :class:`Pose`."""
    p = _vector(pose.position, 3, 'pose position')
    q = _vector(pose.quaternion, 4, 'pose quaternion')
    return {'position': dict(zip('xyz', p)), 'orientation': dict(zip('xyzw', q))}


def pose_stamped_dict(pose, seconds):
    """``geometry_msgs/PoseStamped`` dict of a :class:`Pose` at a time (s)."""
    return {'header': {'stamp': time_dict(seconds), 'frame_id': pose.frame_id},
            'pose': pose_dict(pose)}


def pose_from_message(msg):
    """:class:`Pose` of a ``geometry_msgs/PoseStamped`` object."""
    p, q = msg.pose.position, msg.pose.orientation
    return Pose(np.array([p.x, p.y, p.z], dtype=float), np.array([q.x, q.y, q.z, q.w], dtype=float),
                str(msg.header.frame_id))


def to_dict(record):
    """Nested dict of the ``graspq_msgs/msg/ExperimentalGrasp`` message of a record.

    Parameters
    ----------
    record : types.ExperimentalGrasp

    Returns
    -------
    message : dict, field name -> value (nested dicts for nested messages)
    """
    if not isinstance(record, ExperimentalGrasp):
        raise InputError(f'expected an ExperimentalGrasp, got {type(record).__name__}')
    if record.score not in SCORES:
        raise InputError(f'score must be one of {", ".join(SCORES)}, got {record.score!r}')
    if record.last_step not in PROTOCOL_STEPS:
        raise InputError(f'last_step must be one of {", ".join(PROTOCOL_STEPS)}, '
                         f'got {record.last_step!r}')
    for name in ('try_index', 'orientation_id'):
        if int(getattr(record, name)) < 0:
            raise InputError(f'{name} must be >= 0, got {getattr(record, name)}')
    names = [str(n) for n in record.joint_names]
    positions = (np.zeros(0) if record.joint_positions is None
                 else np.asarray(record.joint_positions, dtype=float).reshape(-1))
    if len(positions) and len(positions) != len(names):
        raise InputError(f'{len(positions)} joint positions for {len(names)} joint names')
    stamp = record.stamp
    metrics: dict[str, Any] = {}
    for name in METRIC_NAMES:
        metrics[name.lower()] = float(record.metrics.get(name, math.nan))
        metrics[f'{name.lower()}_normalized'] = float(record.metrics_normalized.get(name, math.nan))
    metrics['normalization_id'] = record.normalization_id
    metrics['force_closure'] = bool(record.force_closure)
    return {
        'header': {'stamp': time_dict(stamp), 'frame_id': record.hand_pose.frame_id},
        'try_id': record.try_id, 'candidate_id': record.candidate_id,
        'cluster_id': record.cluster_id, 'group_id': record.group_id,
        'try_index': int(record.try_index), 'object_id': record.object_id,
        'variant': record.variant, 'hand': record.hand,
        'object_mass': float(record.object_mass), 'object_volume': float(record.object_volume),
        'orientation_id': int(record.orientation_id),
        'gravity': dict(zip('xyz', _vector(record.gravity, 3, 'gravity'))),
        'estimated_object_pose': pose_stamped_dict(record.estimated_object_pose, stamp),
        'true_object_pose': pose_stamped_dict(record.true_object_pose, stamp),
        'hand_pose': pose_stamped_dict(record.hand_pose, stamp),
        'joints': {'header': {'stamp': time_dict(stamp), 'frame_id': ''},
                   'name': names, 'position': positions},
        'contacts': [_contact_dict(c, names) for c in record.contacts],
        'metrics': metrics,
        'score': {'value': SCORES.index(record.score)},
        'reason': record.reason,
        'last_step': {'value': PROTOCOL_STEPS.index(record.last_step)},
        'lift_height': float(record.lift_height), 'hold_time': float(record.hold_time),
    }


def to_message(record, store=None):
    """The rosbags typestore object of a record's ``graspq_msgs/msg/ExperimentalGrasp``."""
    from graspq_core.bags.msgtypes import make_message, typestore

    return make_message(store or typestore(), EXPERIMENTAL_GRASP, to_dict(record))


def from_message(msg):
    """:class:`ExperimentalGrasp` of an ``ExperimentalGrasp`` message object.

    Metrics come back with all ten names (NaN where the message has NaN).
    """
    names = tuple(str(n) for n in msg.joints.name)
    positions = np.asarray(msg.joints.position, dtype=float)
    m = msg.metrics
    score, step = int(msg.score.value), int(msg.last_step.value)
    if score >= len(SCORES) or step >= len(PROTOCOL_STEPS):
        raise InputError(f'try {msg.try_id}: unknown score {score} or step {step}')
    return ExperimentalGrasp(
        try_id=str(msg.try_id), candidate_id=str(msg.candidate_id),
        cluster_id=str(msg.cluster_id), group_id=str(msg.group_id),
        try_index=int(msg.try_index), object_id=str(msg.object_id), variant=str(msg.variant),
        hand=str(msg.hand), object_mass=float(msg.object_mass),
        object_volume=float(msg.object_volume), orientation_id=int(msg.orientation_id),
        gravity=np.array([msg.gravity.x, msg.gravity.y, msg.gravity.z], dtype=float),
        estimated_object_pose=pose_from_message(msg.estimated_object_pose),
        true_object_pose=pose_from_message(msg.true_object_pose),
        hand_pose=pose_from_message(msg.hand_pose),
        joint_names=names, joint_positions=positions if len(positions) else None,
        contacts=[_contact_from_message(c, names) for c in msg.contacts],
        metrics={n: float(getattr(m, n.lower())) for n in METRIC_NAMES},
        metrics_normalized={n: float(getattr(m, f'{n.lower()}_normalized')) for n in METRIC_NAMES},
        normalization_id=str(m.normalization_id), force_closure=bool(m.force_closure),
        score=SCORES[score], reason=str(msg.reason), last_step=PROTOCOL_STEPS[step],
        lift_height=float(msg.lift_height), hold_time=float(msg.hold_time),
        stamp=time_seconds(msg.header.stamp))


def _vector(value, n, what):
    v = np.asarray(value, dtype=float).reshape(-1)
    if v.shape != (n,):
        raise InputError(f'{what} must have {n} components, got {v.size}')
    return [float(x) for x in v]


def _contact_dict(contact, names):
    joints = []
    for j in contact.joints:
        if isinstance(j, str):
            joints.append(j)
        elif 0 <= int(j) < len(names):
            joints.append(names[int(j)])
        else:
            joints.append(str(int(j)))
    return {'point': dict(zip('xyz', _vector(contact.point, 3, 'contact point'))),
            'normal': dict(zip('xyz', _vector(contact.normal, 3, 'contact normal'))),
            'link': contact.link, 'joints': joints, 'force': float(contact.force)}


def _contact_from_message(msg, names):
    joints = []
    for j in msg.joints:
        j = str(j)
        if j in names:
            joints.append(names.index(j))
        elif j.isdigit():
            joints.append(int(j))
        else:
            joints.append(j)
    return Contact(point=np.array([msg.point.x, msg.point.y, msg.point.z], dtype=float),
                   normal=np.array([msg.normal.x, msg.normal.y, msg.normal.z], dtype=float),
                   link=str(msg.link), joints=tuple(joints), force=float(msg.force))
