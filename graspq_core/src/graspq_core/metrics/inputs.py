"""Checked grasp inputs for the metrics: arrays in, one-line :class:`InputError` out.

Everything the metrics read goes through :func:`check_grasp` (Python arrays) or
:func:`grasp_from_json` (the hand-agnostic JSON of ``graspq metrics``), so the metric functions
themselves can assume finite, well-shaped, unit-normal input.
"""

import dataclasses
from dataclasses import dataclass
import math
import numbers

import numpy as np

from graspq_core.constants import MAX_CONE_EDGES, MAX_FRICTION
from graspq_core.errors import InputError
from graspq_core.types import Joint

#: Joint types the hand Jacobian understands (``continuous`` is a revolute joint without limits).
REVOLUTE_TYPES = ('revolute', 'continuous')
PRISMATIC_TYPES = ('prismatic',)
_JOINT_TYPES = frozenset(REVOLUTE_TYPES + PRISMATIC_TYPES)

#: Caps on one grasp (docs/reliability.md): above them a grasp is refused, so that no input can
#: make the metrics run for minutes or allocate gigabytes. Every metric's memory is linear in the
#: number of contacts; the wrench hull's time grows faster (see :mod:`.wrench_space`).
MAX_CONTACTS = 10_000
MAX_JOINTS = 64
#: Physical ranges: coordinates and lengths in metres, the friction coefficient mu.
MAX_COORDINATE = 1e4


@dataclass
class GraspInput:
    """One checked grasp, in one frame, ready for the metrics.

    points : (n, 3) float, metres, contact points
    normals : (n, 3) float, unit, pointing into the object
    center : (3,) float, metres, the object reference point p
    distance_max : float, metres, > 0: torque scale rho and the QB1 normaliser
    joint_origin, joint_axis : (n_q, 3) float, or None when no hand joints are known
    joint_revolute : (n_q,) bool
    joint_position, joint_lower, joint_upper : (n_q,) float
    contact_joints : (n, n_q) bool, True where joint j moves contact i, or None when unknown
    area_max, volume_max : float > 0 or None
    friction : float >= 0, Coulomb mu
    cone_edges : int >= 3, edges of each linearised friction cone
    checked : bool, whether :func:`validate` has run (values finite, normals and axes unit)
    """

    points: np.ndarray
    normals: np.ndarray
    center: np.ndarray
    distance_max: float
    joint_origin: np.ndarray | None = None
    joint_axis: np.ndarray | None = None
    joint_revolute: np.ndarray | None = None
    joint_position: np.ndarray | None = None
    joint_lower: np.ndarray | None = None
    joint_upper: np.ndarray | None = None
    contact_joints: np.ndarray | None = None
    area_max: float | None = None
    volume_max: float | None = None
    friction: float = 0.4
    cone_edges: int = 8
    checked: bool = False

    @property
    def n_contacts(self):
        return len(self.points)

    @property
    def n_joints(self):
        return 0 if self.joint_origin is None else len(self.joint_origin)


def _is_number(v):
    # type() first: plain floats and ints are the norm and the abstract check is slow
    t = type(v)
    return t is float or t is int or (isinstance(v, numbers.Real) and not isinstance(v, bool))


def _brief(value):
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + '...'


def _check_numbers(value, name, depth=0):
    """Refuse strings, booleans and other non-numbers anywhere in a (nested) sequence."""
    if isinstance(value, np.ndarray):
        if value.dtype.kind not in 'iuf':
            raise InputError(f'{name} must be numbers, not {value.dtype.kind!r}-typed values')
        return
    if isinstance(value, (list, tuple)):
        if depth > 2:
            raise InputError(f'{name} is nested too deeply')
        for v in value:
            if not _is_number(v):
                _check_numbers(v, name, depth + 1)
        return
    if not _is_number(value):
        raise InputError(f'{name} must be numbers, got {_brief(value)}')


def _vector3(value, name):
    if not (isinstance(value, (list, tuple, np.ndarray)) and len(value) == 3):
        raise InputError(f'{name} must be 3 numbers')
    _check_numbers(value, name)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise InputError(f'{name} must be 3 finite numbers') from None
    if arr.shape != (3,):
        raise InputError(f'{name} must be 3 numbers, got shape {arr.shape}')
    if not np.isfinite(arr).all():
        raise InputError(f'{name} is not finite')
    return arr


def _number(value, name, positive=False, minimum=None, optional=False, maximum=None):
    if value is None and optional:
        return None
    if not _is_number(value):
        raise InputError(f'{name} must be a number, got {_brief(value)}')
    try:
        value = float(value)
    except OverflowError:
        raise InputError(f'{name} is not finite (too large)') from None
    if not math.isfinite(value):
        raise InputError(f'{name} is not finite')
    if positive and value <= 0:
        raise InputError(f'{name} must be > 0, got {value:g}')
    if minimum is not None and value < minimum:
        raise InputError(f'{name} must be >= {minimum:g}, got {value:g}')
    if maximum is not None and value > maximum:
        raise InputError(f'{name} must be <= {maximum:g}, got {value:g}')
    return value


def _unit_rows(arr, label):
    # Scale each row by its largest component first: squaring a component of 1e200 overflows
    # and one of 1e-200 underflows, and either would lose the direction the row carries.
    scale = np.abs(arr).max(axis=1)
    if scale.min() == 0.0:
        raise InputError(label(int(np.argmin(scale))) + ' has zero length')
    scaled = arr / scale[:, None]
    norms = np.sqrt(np.einsum('ij,ij->i', scaled, scaled))
    return scaled / norms[:, None]


def _in_range(arr, label, limit=MAX_COORDINATE):
    big = np.abs(arr) > limit
    if big.any():
        i = int(np.argwhere(big)[0, 0])
        raise InputError(f'{label(i)} is out of range (|x| > {limit:g} m)')


def _finite_rows(arr, label):
    if not np.isfinite(arr).all():
        raise InputError(label(int(np.argwhere(~np.isfinite(arr))[0, 0])) + ' is not finite')


def check_grasp(points, normals, center, distance_max, joints=None, contact_joints=None,
                area_max=None, volume_max=None, friction=0.4, cone_edges=8):
    """Check and pack one grasp; raise :class:`InputError` on anything malformed.

    Parameters
    ----------
    points : (n, 3) float, metres
        Contact points, n >= 1.
    normals : (n, 3) float
        Contact normals pointing into the object; any non-zero length (they are normalised).
    center : (3,) float, metres
        Object reference point p (the bounding-box centre in graspq).
    distance_max : float, metres
        Largest distance from p to a corner of the object's bounding box; > 0.
    joints : list of :class:`graspq_core.types.Joint` or None
        Hand joints in the frame of ``points``.
    contact_joints : sequence of sequences of int, or None
        For contact i, the indices into ``joints`` of the joints whose motion moves it.
    area_max, volume_max : float > 0 or None
        Per-hand constants for QB2 and QC2.
    friction : float >= 0
        Coulomb friction coefficient mu.
    cone_edges : int >= 3
        Edges of each linearised friction cone.

    Returns
    -------
    GraspInput
    """
    return validate(extract(points, normals, center, distance_max, joints, contact_joints,
                            area_max, volume_max, friction, cone_edges))


def extract(points, normals, center, distance_max, joints=None, contact_joints=None,
            area_max=None, volume_max=None, friction=0.4, cone_edges=8):
    """The arrays of a grasp with shapes, types and indices checked, values not yet.

    This is the cheap half of :func:`check_grasp` (the batch pool does it in the parent and
    :func:`validate` in the workers). Same parameters as :func:`check_grasp`.

    Returns
    -------
    GraspInput with ``checked`` False
    """
    if hasattr(points, '__len__') and len(points) > MAX_CONTACTS:
        raise InputError(f'a grasp has at most {MAX_CONTACTS} contacts, got {len(points)}')
    points = _array(points, 'points')
    if points.ndim != 2 or points.shape[1] != 3:
        raise InputError(f'points must have shape (n, 3), got {points.shape}')
    if len(points) == 0:
        raise InputError('a grasp needs at least one contact')
    normals = _array(normals, 'normals')
    if normals.shape != points.shape:
        raise InputError(f'normals must have shape ({len(points)}, 3), got {normals.shape}')
    center = _array(center, 'center')
    if center.shape != (3,):
        raise InputError(f'center must be 3 numbers, got shape {center.shape}')
    grasp = GraspInput(points, normals, center,
                       _number(distance_max, 'distance_max', positive=True,
                               maximum=MAX_COORDINATE),
                       area_max=_number(area_max, 'area_max', positive=True, optional=True),
                       volume_max=_number(volume_max, 'volume_max', positive=True, optional=True),
                       friction=_number(friction, 'friction', minimum=0.0, maximum=MAX_FRICTION),
                       cone_edges=_cone_edges(cone_edges))
    if joints:
        _extract_joints(grasp, joints, contact_joints)
    return grasp


def validate(grasp):
    """Finish checking an :func:`extract` ed grasp: finite values, non-zero normals and axes,
    lower < upper. Normalises the normals and axes.

    Returns
    -------
    GraspInput with ``checked`` True (a new object; the input is not modified)
    """
    if grasp.checked:
        return grasp
    _finite_rows(grasp.points, lambda i: f'points[{i}]')
    _finite_rows(grasp.normals, lambda i: f'normals[{i}]')
    _finite_rows(grasp.center[None], lambda i: 'center')
    _in_range(grasp.points, lambda i: f'points[{i}]')
    _in_range(grasp.center[None], lambda i: 'center')
    out = dataclasses.replace(grasp, normals=_unit_rows(grasp.normals, lambda i: f'normals[{i}]'),
                              checked=True)
    if grasp.n_joints:
        _finite_rows(grasp.joint_origin, lambda j: f'joints[{j}].origin')
        _finite_rows(grasp.joint_axis, lambda j: f'joints[{j}].axis')
        _in_range(grasp.joint_origin, lambda j: f'joints[{j}].origin')
        limits = np.stack([grasp.joint_position, grasp.joint_lower, grasp.joint_upper], axis=1)
        if not np.isfinite(limits).all():
            j, k = np.argwhere(~np.isfinite(limits))[0]
            raise InputError(f'joints[{j}].{("position", "lower", "upper")[k]} is not finite')
        wrong = np.flatnonzero(~(grasp.joint_lower < grasp.joint_upper))
        if wrong.size:
            j = int(wrong[0])
            raise InputError(f'joints[{j}]: lower ({grasp.joint_lower[j]:g}) must be below '
                             f'upper ({grasp.joint_upper[j]:g})')
        out.joint_axis = _unit_rows(grasp.joint_axis, lambda j: f'joints[{j}].axis')
    return out


def _array(value, name):
    if not isinstance(value, np.ndarray) or value.dtype.kind not in 'fiu':
        _check_numbers(value, name)
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise InputError(f'{name} must be finite numbers') from None


def _cone_edges(value):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        else:
            raise InputError(f'cone_edges must be an integer, got {_brief(value)}')
    if not 3 <= value <= MAX_CONE_EDGES:
        raise InputError(f'cone_edges must be in [3, {MAX_CONE_EDGES}], got {_brief(value)}')
    return int(value)


def _extract_joints(grasp, joints, contact_joints):
    n_q = len(joints)
    if n_q > MAX_JOINTS:
        raise InputError(f'a hand has at most {MAX_JOINTS} joints, got {n_q}')
    joints = [_joint_from_dict(j, f'joints[{i}]') if type(j) is dict else j
              for i, j in enumerate(joints)]
    types = [j.type for j in joints]
    if not set(types) <= _JOINT_TYPES:
        j = next(i for i, t in enumerate(types) if t not in _JOINT_TYPES)
        raise InputError(f'joints[{j}].type must be revolute, continuous or prismatic, '
                         f'got {types[j]!r}')
    # One array per field; the slow per-joint path below only names the culprit.
    try:
        origin = np.array([j.origin for j in joints], dtype=float)
        axis = np.array([j.axis for j in joints], dtype=float)
        limits = np.array([(j.position, j.lower, j.upper) for j in joints], dtype=float)
        ok = origin.shape == (n_q, 3) and axis.shape == (n_q, 3)
    except (TypeError, ValueError):
        ok = False
    if not ok:
        for j, joint in enumerate(joints):
            _vector3(joint.origin, f'joints[{j}].origin')
            _vector3(joint.axis, f'joints[{j}].axis')
            for key in ('position', 'lower', 'upper'):
                _number(getattr(joint, key), f'joints[{j}].{key}')
        raise InputError('joints are malformed')
    grasp.joint_origin = origin
    grasp.joint_axis = axis
    grasp.joint_revolute = np.array([t in REVOLUTE_TYPES for t in types], dtype=bool)
    grasp.joint_position, grasp.joint_lower, grasp.joint_upper = limits.T.copy()
    if contact_joints is None:
        return
    if len(contact_joints) != grasp.n_contacts:
        raise InputError(f'contact_joints must have one entry per contact '
                         f'({grasp.n_contacts}), got {len(contact_joints)}')
    rows, cols = [], []
    for i, indices in enumerate(contact_joints):
        for j in indices or ():
            # type() first: the abstract-class check is slow and plain ints are the norm.
            if not (type(j) is int or (isinstance(j, numbers.Integral)
                                       and not isinstance(j, bool))) or not 0 <= j < n_q:
                raise InputError(f'contacts[{i}].joints: {j!r} is not a joint index '
                                 f'(0..{n_q - 1})')
            rows.append(i)
            cols.append(j)
    mask = np.zeros((grasp.n_contacts, n_q), dtype=bool)
    mask[rows, cols] = True
    grasp.contact_joints = mask


def _field(obj, key, where, kind=dict, required=True):
    if not isinstance(obj, dict):
        raise InputError(f'{where} must be a JSON object')
    if key not in obj or obj[key] is None:
        if required:
            raise InputError(f'{where} has no "{key}"')
        return None
    value = obj[key]
    if kind is not None and not isinstance(value, kind):
        raise InputError(f'{where}.{key} must be a JSON {_KIND_NAMES[kind]}')
    return value


_KIND_NAMES = {dict: 'object', list: 'array', str: 'string'}


def _joint_from_dict(spec, where):
    if not isinstance(spec, dict):
        raise InputError(f'{where} must be a JSON object')
    return Joint(name=str(spec.get('name', '')),
                 type=_field(spec, 'type', where, str),
                 origin=_field(spec, 'origin', where, None),
                 axis=_field(spec, 'axis', where, None),
                 position=_field(spec, 'position', where, None),
                 lower=_field(spec, 'lower', where, None),
                 upper=_field(spec, 'upper', where, None))


def grasp_from_json(obj):
    """Check and pack one grasp given in the JSON form of ``graspq metrics``.

    ``{"contacts": [{"point", "normal", "joints"?}], "object": {"center", "distance_max"},
    "hand"?: {"joints"?: [{"type", "origin", "axis", "position", "lower", "upper"}],
    "area_max"?, "volume_max"?}, "friction"?, "cone_edges"?}``; unknown keys are ignored.

    Returns
    -------
    GraspInput
    """
    contacts = _field(obj, 'contacts', 'grasp', list)
    if not contacts:
        raise InputError('grasp.contacts is empty: a grasp needs at least one contact')
    if len(contacts) > MAX_CONTACTS:
        raise InputError(f'a grasp has at most {MAX_CONTACTS} contacts, got {len(contacts)}')
    points, normals, contact_joints = [], [], []
    for i, contact in enumerate(contacts):
        where = f'contacts[{i}]'
        points.append(_vector3(_field(contact, 'point', where, None), f'{where}.point'))
        normal = _vector3(_field(contact, 'normal', where, None), f'{where}.normal')
        if not normal.any():
            raise InputError(f'{where}.normal has zero length')
        normals.append(normal)
        contact_joints.append(_field(contact, 'joints', where, list, required=False))
    body = _field(obj, 'object', 'grasp')
    hand = _field(obj, 'hand', 'grasp', required=False) or {}
    joints = [_joint_from_dict(spec, f'hand.joints[{j}]')
              for j, spec in enumerate(_field(hand, 'joints', 'hand', list, required=False) or ())]
    known = any(c is not None for c in contact_joints)
    return check_grasp(
        np.array(points), np.array(normals),
        _field(body, 'center', 'object', None), _field(body, 'distance_max', 'object', None),
        joints=joints or None,
        contact_joints=[c or () for c in contact_joints] if known else None,
        area_max=hand.get('area_max'), volume_max=hand.get('volume_max'),
        friction=obj.get('friction', 0.4), cone_edges=obj.get('cone_edges', 8))


_KEYWORDS = ('points', 'normals', 'center', 'distance_max', 'joints', 'contact_joints',
             'area_max', 'volume_max', 'friction', 'cone_edges')


def as_grasp_input(item, check=True):
    """Turn one batch item into a :class:`GraspInput`.

    ``item`` is a :class:`GraspInput`, a JSON-form dict (has ``"contacts"``) or a dict of
    :func:`check_grasp` keyword arguments (has ``"points"``). With ``check=False`` a keyword dict
    is only :func:`extract` ed (the rest of the checks is left to :func:`validate`).
    """
    if isinstance(item, GraspInput):
        return validate(item) if check else item
    if isinstance(item, dict):
        if 'contacts' in item:
            return grasp_from_json(item)
        if 'points' in item:
            unknown = set(item) - set(_KEYWORDS)
            if unknown:
                raise InputError(f'unknown grasp field(s): {", ".join(sorted(unknown))}')
            missing = {'points', 'normals', 'center', 'distance_max'} - set(item)
            if missing:
                raise InputError(f'grasp is missing {", ".join(sorted(missing))}')
            return check_grasp(**item) if check else extract(**item)
    raise InputError('a grasp must be a JSON object with "contacts" (or a dict with "points")')
