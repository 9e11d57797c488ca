"""Input contracts at the edge of the graph: caps, frames, workspace and physical ranges.

Everything a peer sends is checked here before any work starts; a violation is an
:class:`graspq_core.errors.InputError` with one line naming the field. The caps and ranges are
documented in docs/reliability.md.
"""

import math

import numpy as np

from graspq_core.constants import METRIC_NAMES
from graspq_core.errors import InputError
from graspq_nodes import conversions as cv
from graspq_nodes.policy import check_name, FilePolicy
from graspq_nodes.spin import declare

#: Caps (defaults of the read-only parameters of the same names).
MAX_CANDIDATES = 2000          # candidates per GenerateCandidates / EvaluateGrasps / RankGrasps
MAX_EVALUATIONS = 2000         # evaluations per PredictGrasps
MAX_GRASPS = 2000              # ranked grasps per RankGrasps answer
MAX_TRIES = 20                 # tries per ExecuteGrasp goal
MAX_CONTACTS = 10_000          # contacts per evaluation or try (graspq_core.metrics cap)
MAX_JOINTS = 64                # joints per preshape / joint state
MAX_SEED = 2 ** 63 - 1
#: A hand pose in the object frame farther than this (m) from the object origin is refused.
MAX_HAND_DISTANCE = 1.0
#: Largest |metric value| accepted by the predictor (the metrics are O(1); 1e308 overflows it).
MAX_METRIC = 1e6
MAX_MASS = 1000.0              # kg
MAX_VOLUME = 10.0              # m^3
MAX_GRAVITY = 100.0            # m/s^2
MAX_FRICTION = 10.0
MAX_ANGLE = 4 * math.pi        # rad, joint values and approach angles


def declare_policy(node):
    """The node's :class:`FilePolicy` from its read-only ``data_dirs`` parameter."""
    dirs = declare(node, 'data_dirs', [''], "folders hands, meshes and models may be loaded from "
                   "(besides the built-ins); [''] = none", read_only=True)
    return FilePolicy([d for d in dirs if d])


def declare_cap(node, name, default, what):
    value = declare(node, name, default, f'cap: {what}', read_only=True)
    if not isinstance(value, int) or value < 1:
        raise InputError(f'{name} must be a positive integer, got {value!r}')
    return value


class Workspace:
    """The fixed frame and the box (in it) that object poses must lie in."""

    def __init__(self, fixed_frame='world', low=(-2.0, -2.0, -1.0), high=(2.0, 2.0, 2.0)):
        self.fixed_frame = fixed_frame
        self.low, self.high = np.array(low, float), np.array(high, float)
        if (self.low.shape != (3,) or self.high.shape != (3,)
                or not (np.isfinite(self.low).all() and np.isfinite(self.high).all())
                or not (self.low < self.high).all()):
            raise InputError('workspace_min / workspace_max must be 3 finite numbers, min < max')
        if not fixed_frame:
            raise InputError('fixed_frame is empty')

    @classmethod
    def declare(cls, node):
        frame = declare(node, 'fixed_frame', 'world',
                        'the one frame object poses may be given in', read_only=True)
        low = declare(node, 'workspace_min', [-2.0, -2.0, -1.0],
                      'workspace box, lower corner (x, y, z) in fixed_frame, m', read_only=True)
        high = declare(node, 'workspace_max', [2.0, 2.0, 2.0],
                       'workspace box, upper corner (x, y, z) in fixed_frame, m', read_only=True)
        return cls(frame, low, high)

    def object_pose(self, msg, what='object_pose'):
        """geometry_msgs/PoseStamped -> types.Pose in the fixed frame inside the workspace."""
        frame = msg.header.frame_id
        if frame != self.fixed_frame:
            raise InputError(f'{what}: unknown frame {brief(frame)} (poses are given in '
                             f'{self.fixed_frame!r})')
        pose = _pose(msg, what)
        p = pose.position
        if not ((p >= self.low).all() and (p <= self.high).all()):
            raise InputError(f'{what}: position {_vec(p)} m is outside the workspace '
                             f'[{_vec(self.low)}, {_vec(self.high)}]')
        return pose


def brief(text):
    """``repr(text)``, cut to 40 characters: names from a peer in a one-line error."""
    text = repr(text)
    return text if len(text) <= 40 else text[:37] + '...'


def _vec(v):
    return '(' + ', '.join(f'{x:.3g}' for x in v) + ')'


def _pose(msg, what, default_frame=None):
    try:
        return cv.pose_from_msg(msg, default_frame)
    except InputError as exc:
        raise InputError(f'{what}: {exc}') from None


def finite(value, what, low=-math.inf, high=math.inf):
    if not (math.isfinite(value) and low <= value <= high):
        raise InputError(f'{what} must be a finite number in [{low:g}, {high:g}], got {value!r}')
    return value


def seed(value, what='seed'):
    if not 0 <= value <= MAX_SEED:
        raise InputError(f'{what} must be in [0, 2^63 - 1], got {value}')
    return int(value)


def count(value, cap, what):
    if value > cap:
        raise InputError(f'{what} is {value}, the cap is {cap}')
    return int(value)


def vector(msg, what, limit=1e4):
    v = cv.vec(msg)
    if not (np.isfinite(v).all() and (np.abs(v) <= limit).all()):
        raise InputError(f'{what} must be finite and within {limit:g}')
    return v


def joint_state(msg, what, limit=MAX_ANGLE):
    if len(msg.name) != len(msg.position):
        raise InputError(f'{what}: names and positions differ in length')
    if len(msg.name) > MAX_JOINTS:
        raise InputError(f'{what}: more than {MAX_JOINTS} joints')
    for i, n in enumerate(msg.name):
        check_name(n, f'{what} joint name')
        if n in msg.name[:i]:   # which of the two positions would the hand take?
            raise InputError(f'{what}: names joint {brief(n)} twice')
    values = np.array(msg.position, float)
    if not (np.isfinite(values).all() and (np.abs(values) <= limit).all()):
        raise InputError(f'{what}: joint values must be finite and within {limit:g}')


def candidate(msg, what='candidate', hand=None):
    """Check a graspq_msgs/GraspCandidate; returns candidates.Candidate.

    hand : HandModel or None; when given, the preshape may only name its joints.
    """
    where = f'{what} {brief(msg.id)}' if msg.id else what
    if not msg.id:
        raise InputError(f'{what} has an empty id')
    check_name(msg.id, f'{what} id')
    check_name(msg.object_id, f'{where}: object_id')
    check_name(msg.hand, f'{where}: hand')
    if msg.hand_pose.header.frame_id not in ('', 'object'):
        raise InputError(f'{where}: hand_pose must be in the object frame, not '
                         f'{brief(msg.hand_pose.header.frame_id)}')
    pose = _pose(msg.hand_pose, f'{where}: hand_pose', 'object')
    if np.linalg.norm(pose.position) > MAX_HAND_DISTANCE:
        raise InputError(f'{where}: hand_pose is more than {MAX_HAND_DISTANCE:g} m from the '
                         'object')
    joint_state(msg.preshape, f'{where}: preshape')
    if hand is not None:
        unknown = set(msg.preshape.name) - set(hand.joint_names)
        if unknown:
            raise InputError(f'{where}: preshape names joints the hand {hand.name} does not '
                             f'have: {", ".join(sorted(unknown)[:3])}')
    for name in ('surface_point', 'surface_normal', 'approach_direction'):
        vector(getattr(msg, name), f'{where}: {name}')
    finite(msg.alpha, f'{where}: alpha', -MAX_ANGLE, MAX_ANGLE)
    finite(msg.roll, f'{where}: roll', -MAX_ANGLE, MAX_ANGLE)
    finite(msg.standoff, f'{where}: standoff', 0.0, MAX_HAND_DISTANCE)
    if 1000 < msg.preshape_index < 2 ** 32 - 1:   # 2^32 - 1: -1, a preshape of its own
        raise InputError(f'{where}: preshape_index out of range')
    finite(msg.support_margin, f'{where}: support_margin', 0.0, 0.1)
    return cv.candidate_from_msg(msg)


def metrics(msg, what):
    """A graspq_msgs/QualityMetrics the predictor can use: values finite (or NaN for undefined),
    within MAX_METRIC, at least one defined."""
    values = [getattr(msg, n.lower()) for n in METRIC_NAMES]
    if any(math.isinf(v) or (math.isfinite(v) and abs(v) > MAX_METRIC) for v in values):
        bad = next(n for n, v in zip(METRIC_NAMES, values)
                   if math.isinf(v) or (math.isfinite(v) and abs(v) > MAX_METRIC))
        raise InputError(f'{what}: {bad} must be finite and within {MAX_METRIC:g} (or NaN when '
                         'undefined)')
    if all(math.isnan(v) for v in values):
        raise InputError(f'{what}: every metric is NaN; nothing to predict from')


def contacts(msgs, what):
    if len(msgs) > MAX_CONTACTS:
        raise InputError(f'{what}: more than {MAX_CONTACTS} contacts')


def context(mass, volume, gravity):
    """PredictGrasps' optional context (0 = unknown)."""
    finite(mass, 'object_mass', 0.0, MAX_MASS)
    finite(volume, 'object_volume', 0.0, MAX_VOLUME)
    vector(gravity, 'gravity', MAX_GRAVITY)
