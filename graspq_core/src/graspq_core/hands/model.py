"""Hand models: a URDF plus a small YAML description, read into a :class:`HandModel`.

A hand is one folder ``hands/<name>/`` holding ``hand.urdf`` and ``hand.yaml``; nothing else in the
code names a hand. The YAML says which joints the closing rule drives, how they are coupled, their
torque thresholds, the preshapes, the palm offset and the per-hand metric constants (docs/hands.md).
"""

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from graspq_core.constants import FRICTION
from graspq_core.errors import InputError
from graspq_core.files import check_input_file

MOVABLE_TYPES = ('revolute', 'prismatic', 'continuous')
#: Largest hand.yaml or URDF read (bytes); the built-in ones are a few kB.
MAX_FILE_BYTES = 1 << 20
#: Largest palm offset accepted, m.
MAX_PALM_OFFSET = 1.0


@dataclass
class UrdfJoint:
    """One URDF joint, as written in the file (parent-frame origin, child-frame axis)."""

    name: str
    type: str
    parent: str
    child: str
    xyz: np.ndarray
    rpy: np.ndarray
    axis: np.ndarray
    lower: float
    upper: float
    effort: float
    velocity: float


def _floats(text, default):
    return np.array([float(v) for v in text.split()]) if text else np.array(default, dtype=float)


def parse_urdf(path):
    """Read the joints of a URDF file.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    root_link : str
    joints : list of UrdfJoint, in file order (the order pybullet gives them indices)
    """
    check_input_file(path, 'URDF')
    try:
        if Path(path).stat().st_size > MAX_FILE_BYTES:
            raise InputError(f'URDF {Path(path).name} is larger than {MAX_FILE_BYTES} bytes')
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise InputError(f'cannot read URDF {Path(path).name}: '
                         f'{getattr(exc, "strerror", None) or exc}'.splitlines()[0]) from None
    try:
        return _urdf_joints(root, path)
    except (AttributeError, TypeError, ValueError) as exc:
        if isinstance(exc, InputError):
            raise
        raise InputError(f'URDF {Path(path).name} is malformed: a joint lacks a parent, child or '
                         'numeric attribute') from None


def _urdf_joints(root, path):
    joints = []
    for el in root.findall('joint'):
        origin = el.find('origin')
        axis = el.find('axis')
        limit = el.find('limit')
        kind = el.get('type')
        lower = float(limit.get('lower', 0.0)) if limit is not None else 0.0
        upper = float(limit.get('upper', 0.0)) if limit is not None else 0.0
        if kind == 'continuous':
            lower, upper = -math.pi, math.pi
        joints.append(UrdfJoint(
            name=el.get('name'), type=kind, parent=el.find('parent').get('link'),
            child=el.find('child').get('link'),
            xyz=_floats(origin.get('xyz') if origin is not None else None, [0, 0, 0]),
            rpy=_floats(origin.get('rpy') if origin is not None else None, [0, 0, 0]),
            axis=_floats(axis.get('xyz') if axis is not None else None, [1, 0, 0]),
            lower=lower, upper=upper,
            effort=float(limit.get('effort', 0.0)) if limit is not None else 0.0,
            velocity=float(limit.get('velocity', 0.0)) if limit is not None else 0.0))
    links = [el.get('name') for el in root.findall('link')]
    children = {j.child for j in joints}
    roots = [name for name in links if name not in children]
    if len(roots) != 1:
        raise InputError(f'URDF {path} must have exactly one root link, found {roots}')
    return roots[0], joints


@dataclass
class HandModel:
    """A hand: kinematics from its URDF, closing rule and constants from its YAML.

    Attributes
    ----------
    name : str
    urdf_path : Path
    description : dict, the parsed hand.yaml
    palm_offset : float, metres, hand base origin to the palm surface along +z
    preshapes : list of dict, joint name -> value (mimic joints included)
    area_max : float or None, m^2, contact-polygon area of the fully opened hand (QB2)
    volume_max : float or None, volume of the largest grasp wrench hull seen (QC2)
    joint_names : tuple of str, the movable joints in URDF order (the metrics' joint list)
    link_chains : dict, link name -> tuple of indices into ``joint_names`` that move the link
    """

    name: str
    urdf_path: Path
    description: dict
    root_link: str = ''
    urdf_joints: list = field(default_factory=list)

    @property
    def palm_offset(self):
        return float(self.description['palm_offset'])

    @property
    def friction(self):
        """Coulomb mu of the hand's links on objects (hand.yaml ``friction``; default the
        thesis's :data:`graspq_core.constants.FRICTION`)."""
        return float(self.description.get('friction', FRICTION))

    @property
    def area_max(self):
        value = self.description.get('constants', {}).get('area_max')
        return None if value is None else float(value)

    @property
    def volume_max(self):
        value = self.description.get('constants', {}).get('volume_max')
        return None if value is None else float(value)

    @property
    def movable_joints(self):
        return [j for j in self.urdf_joints if j.type in MOVABLE_TYPES]

    @property
    def joint_names(self):
        return tuple(j.name for j in self.movable_joints)

    @property
    def limits(self):
        """dict joint name -> (lower, upper)."""
        return {j.name: (j.lower, j.upper) for j in self.movable_joints}

    @property
    def mimic(self):
        """dict follower joint -> (leader joint, multiplier); followers copy leaders in
        preshapes."""
        return {k: (v[0], float(v[1])) for k, v in self.description.get('mimic', {}).items()}

    @property
    def preshapes(self):
        out = []
        for shape in self.description.get('preshapes', [{}]):
            full = {name: 0.0 for name in self.joint_names}
            full.update({k: float(v) for k, v in shape.items()})
            for follower, (leader, mult) in self.mimic.items():
                if leader in shape and follower not in shape:
                    full[follower] = mult * float(shape[leader])
            out.append(full)
        return out

    @property
    def fingers(self):
        """dict finger name -> list of link names (base to tip)."""
        return {k: list(v['links']) for k, v in self.description.get('fingers', {}).items()}

    @property
    def link_chains(self):
        index = {name: i for i, name in enumerate(self.joint_names)}
        by_child = {j.child: j for j in self.urdf_joints}
        chains: dict[str, tuple[int, ...]] = {self.root_link: ()}
        for joint in self.urdf_joints:
            link, chain = joint.child, []
            while link in by_child:
                j = by_child[link]
                if j.name in index:
                    chain.append(index[j.name])
                link = j.parent
            chains[joint.child] = tuple(sorted(chain))
        return chains

    def open_configuration(self, preshape=None):
        """Joint values of a preshape with every closing joint at its opening limit.

        Parameters
        ----------
        preshape : dict or None, joint name -> value (default: the first preshape)

        Returns
        -------
        dict joint name -> value
        """
        config = dict(self.preshapes[0] if preshape is None else preshape)
        for name in self.closing_joints:
            lower, upper = self.limits[name]
            config[name] = lower
        return config

    @property
    def closing_joints(self):
        """Names of the joints the closing rule drives."""
        from graspq_core.hands.rules import build_motors
        names = []
        for motor in build_motors(self):
            for stage in motor['stages']:
                names += [n for n in stage['drive'] if n not in names]
        return names

    def joint_data(self, body, client, index=None):
        """The metrics' joint data for a pybullet body in its current state.

        The frame is pybullet's world frame (graspq's closure keeps the object at the world origin,
        so this is also the object frame).

        Parameters
        ----------
        body : int, pybullet body id of this hand
        client : int, pybullet physics client id
        index : dict or None, joint name -> pybullet joint index (looked up when None)

        Returns
        -------
        joints : list of types.Joint, one per name in ``joint_names``
        link_chains : dict, link name -> tuple of indices into ``joints``
        """
        import pybullet as pb
        from scipy.spatial.transform import Rotation

        from graspq_core.types import Joint

        if index is None:
            index = pybullet_joint_index(body, client)
        joints = []
        for uj in self.movable_joints:
            j = index[uj.name]
            # pybullet's URDF link frame of the child is the joint frame; the axis is given in it
            state = pb.getLinkState(body, j, computeForwardKinematics=True, physicsClientId=client)
            rot = Rotation.from_quat(state[5]).as_matrix()
            axis = rot @ (uj.axis / np.linalg.norm(uj.axis))
            position = pb.getJointState(body, j, physicsClientId=client)[0]
            joints.append(Joint(name=uj.name, type=uj.type, origin=np.array(state[4]), axis=axis,
                                position=float(position), lower=uj.lower, upper=uj.upper))
        return joints, self.link_chains


def pybullet_joint_index(body, client):
    """dict joint name -> pybullet joint index (also link name -> same index under 'link:')."""
    import pybullet as pb
    out = {}
    for j in range(pb.getNumJoints(body, physicsClientId=client)):
        info = pb.getJointInfo(body, j, physicsClientId=client)
        out[info[1].decode()] = j
        out['link:' + info[12].decode()] = j
    return out


def read_hand(folder):
    """Load the hand described by ``folder/hand.yaml`` and ``folder/hand.urdf``.

    Parameters
    ----------
    folder : str or Path

    Returns
    -------
    HandModel

    Raises
    ------
    InputError
        On a missing, oversized, non-UTF-8 or malformed hand.yaml or URDF, a URDF outside the
        folder, or a description whose fields have the wrong types (one line each).
    """
    folder = Path(folder)
    yaml_path = folder / 'hand.yaml'
    if not yaml_path.is_file():
        raise InputError(f'{folder} has no hand.yaml')
    try:
        if yaml_path.stat().st_size > MAX_FILE_BYTES:
            raise InputError(f'{yaml_path} is larger than {MAX_FILE_BYTES} bytes')
        description = yaml.safe_load(yaml_path.read_text(encoding='utf-8'))
    except UnicodeDecodeError:
        raise InputError(f'{yaml_path} is not UTF-8 text') from None
    except OSError as exc:
        raise InputError(f'cannot read {yaml_path}: {exc.strerror}') from None
    except yaml.YAMLError as exc:
        raise InputError(f'{yaml_path} is not valid YAML: {str(exc).splitlines()[0]}') from None
    if description is None:
        description = {}
    _check_description(description, yaml_path)
    urdf = description.get('urdf', 'hand.urdf')
    urdf_path = folder / urdf
    # the URDF must be a file of the hand's own folder: a description cannot point elsewhere
    if Path(urdf).is_absolute() or not _inside(urdf_path, folder):
        raise InputError(f'{yaml_path}: urdf must name a file inside the hand folder')
    if not urdf_path.is_file():
        raise InputError(f'{folder} has no URDF {urdf_path.name}')
    root_link, joints = parse_urdf(urdf_path)
    for key in ('palm_offset', 'closing'):
        if key not in description:
            raise InputError(f'{yaml_path} lacks the key {key!r}')
    hand = HandModel(name=description.get('name', folder.name), urdf_path=urdf_path,
                     description=description, root_link=root_link, urdf_joints=joints)
    known = set(hand.joint_names)
    for shape in description.get('preshapes', []):
        unknown = set(shape) - known
        if unknown:
            raise InputError(f'{yaml_path}: preshape names unknown joints {sorted(unknown)}')
    unknown = {k for k, (leader, _) in hand.mimic.items() if k not in known or leader not in known}
    if unknown:
        raise InputError(f'{yaml_path}: mimic names unknown joints {sorted(unknown)}')
    links = {root_link} | {j.child for j in joints}
    unknown = {n for pair in description.get('self_collision_exclude') or [] for n in pair
               if n not in links}
    if unknown:
        raise InputError(f'{yaml_path}: self_collision_exclude names unknown links '
                         f'{sorted(unknown)}')
    try:
        _ = hand.closing_joints  # builds the closing rule's motors: every name and parameter known
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        if isinstance(exc, InputError):
            raise
        raise InputError(f'{yaml_path}: closing rule is malformed ({type(exc).__name__})') from None
    return hand


def _inside(path, folder):
    try:
        Path(path).resolve().relative_to(Path(folder).resolve())
    except ValueError:
        return False
    return True


def _finite_number(value):
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(float(value)) and abs(float(value)) < 1e6)


def _check_description(d, where):
    """Types of the hand.yaml fields the code reads; one-line InputError on the first wrong one."""
    def fail(what):
        raise InputError(f'{where}: {what}')

    if not isinstance(d, dict):
        fail(f'must be a YAML mapping, not a {type(d).__name__}')
    for key in ('name', 'title', 'urdf', 'variant_of'):
        if key in d and not isinstance(d[key], str):
            fail(f'{key} must be a string')
    if 'name' in d and not d['name'].strip():
        fail('name is empty')
    if 'palm_offset' in d and not (_finite_number(d['palm_offset'])
                                   and 0 <= d['palm_offset'] <= MAX_PALM_OFFSET):
        fail(f'palm_offset must be a number in [0, {MAX_PALM_OFFSET}] m')
    if 'friction' in d and not (_finite_number(d['friction']) and 0 <= d['friction'] <= 10):
        fail('friction must be a number in [0, 10]')
    for key in ('closing', 'fingers', 'constants', 'mimic', 'open', 'parameters',
                'parameter_values', 'pregrasp'):
        if key in d and d[key] is not None and not isinstance(d[key], dict):
            fail(f'{key} must be a mapping')
    if 'preshapes' in d:
        shapes = d['preshapes']
        if not isinstance(shapes, list) or not shapes:
            fail('preshapes must be a non-empty list of mappings')
        for shape in shapes:
            if not isinstance(shape, dict) or not all(
                    isinstance(k, str) and _finite_number(v) for k, v in shape.items()):
                fail('each preshape must map joint names to numbers')
    if isinstance(d.get('open'), dict) and not all(
            isinstance(k, str) and _finite_number(v) for k, v in d['open'].items()):
        fail('open must map joint names to numbers')
    for k, v in (d.get('mimic') or {}).items():
        if not (isinstance(v, list) and len(v) == 2 and isinstance(v[0], str)
                and _finite_number(v[1])):
            fail(f'mimic {k!r} must be [leader joint, multiplier]')
    for k, v in (d.get('constants') or {}).items():
        if v is not None and not (_finite_number(v) and v > 0):
            fail(f'constants.{k} must be a positive number')
    for k, v in (d.get('fingers') or {}).items():
        if not (isinstance(v, dict) and isinstance(v.get('links'), list)
                and all(isinstance(link, str) for link in v['links'])):
            fail(f'finger {k!r} must have a list of link names')
    if isinstance(d.get('closing'), dict) and not isinstance(d['closing'].get('rule'), str):
        fail('closing.rule must be a string')
    pairs = d.get('self_collision_exclude')
    if pairs is not None and not (isinstance(pairs, list) and all(
            isinstance(p, list) and len(p) == 2 and all(isinstance(n, str) for n in p)
            for p in pairs)):
        fail('self_collision_exclude must be a list of [link, link] name pairs')
