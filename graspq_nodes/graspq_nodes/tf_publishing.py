"""Live tf of the robot, robot_state_publisher style: the URDF's joints and the joint positions.

:class:`UrdfKinematics` reads a URDF's joint tree (parent and child link, origin, type, axis,
mimic) and turns joint positions into ``parent <- child`` transforms, as robot_state_publisher
does: fixed joints once on ``/tf_static``, the moving joints on ``/tf`` with each joint state.
:class:`RobotTfPublisher` publishes them, plus ``world <- root link`` (static: the arm stands on
the world frame) and the URDF on ``/robot_description`` (latched, mesh paths as ``file://``
URIs so RViz and Foxglove can load them). Frames are REP 103 (x forward, z up, metres); the
names are the URDF's links, with an optional ``frame_prefix`` (robot_state_publisher's
parameter of that name) for two robots on one graph.

tf2_msgs comes from the distribution, or from ``upstream_interfaces/`` where it lacks the
package (tools/setup.sh).
"""

import xml.etree.ElementTree as ET

from geometry_msgs.msg import TransformStamped
import numpy as np
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from scipy.spatial.transform import Rotation
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

from graspq_core.errors import InputError

#: /tf: tf2's broadcaster profile (reliable, volatile, keep last 100)
TF_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE,
                    history=HistoryPolicy.KEEP_LAST, depth=100)
#: /tf_static and /robot_description: latched, so a late subscriber (RViz) still gets them
LATCHED_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL,
                         history=HistoryPolicy.KEEP_LAST, depth=1)
#: Joint types whose transform changes with the joint position.
MOVING = ('revolute', 'continuous', 'prismatic')


def _vector(text, default):
    values = [float(v) for v in (text or default).split()]
    if len(values) != 3 or not np.isfinite(values).all():
        raise InputError(f'URDF vector {text!r} is not 3 finite numbers')
    return np.array(values)


class UrdfKinematics:
    """The joint tree of a URDF.

    Parameters
    ----------
    urdf_text : str, the URDF XML

    Attributes
    ----------
    root : str, the link no joint has as child
    joints : list of dict (name, type, parent, child, origin (4, 4), axis (3,), mimic
        (leader, multiplier, offset) or None), in the file's order
    """

    def __init__(self, urdf_text):
        try:
            robot = ET.fromstring(urdf_text)
        except ET.ParseError as exc:
            raise InputError(f'robot description is not XML: {exc}') from None
        self.joints = []
        for el in robot.findall('joint'):
            origin = el.find('origin')
            matrix = np.eye(4)
            if origin is not None:
                matrix[:3, :3] = Rotation.from_euler(   # URDF rpy: fixed axes x, y, z
                    'xyz', _vector(origin.get('rpy'), '0 0 0')).as_matrix()
                matrix[:3, 3] = _vector(origin.get('xyz'), '0 0 0')
            axis = el.find('axis')
            mimic = el.find('mimic')
            self.joints.append({
                'name': el.get('name'), 'type': el.get('type'),
                'parent': el.find('parent').get('link'), 'child': el.find('child').get('link'),
                'origin': matrix,
                'axis': _vector(axis.get('xyz') if axis is not None else None, '1 0 0'),
                'mimic': None if mimic is None else (
                    mimic.get('joint'), float(mimic.get('multiplier', 1.0)),
                    float(mimic.get('offset', 0.0)))})
        children = {j['child'] for j in self.joints}
        roots = [el.get('name') for el in robot.findall('link') if el.get('name') not in children]
        if len(roots) != 1:
            raise InputError(f'robot description has {len(roots)} root links, not 1')
        self.root = roots[0]

    def fixed(self):
        """[(parent, child, (4, 4) parent <- child)] of the fixed joints."""
        return [(j['parent'], j['child'], j['origin']) for j in self.joints
                if j['type'] not in MOVING]

    def moving(self, positions):
        """[(parent, child, (4, 4) parent <- child)] of the moving joints at ``positions``
        (dict joint name -> rad or m); a mimic joint follows its leader, a joint with no
        position (and no leader with one) is left out, as robot_state_publisher does."""
        out = []
        for j in self.joints:
            if j['type'] not in MOVING:
                continue
            q = positions.get(j['name'])
            if q is None and j['mimic'] is not None and j['mimic'][0] in positions:
                leader, multiplier, offset = j['mimic']
                q = multiplier * positions[leader] + offset
            if q is None:
                continue
            motion = np.eye(4)
            axis = j['axis'] / np.linalg.norm(j['axis'])
            if j['type'] == 'prismatic':
                motion[:3, 3] = axis * float(q)
            else:
                motion[:3, :3] = Rotation.from_rotvec(axis * float(q)).as_matrix()
            out.append((j['parent'], j['child'], j['origin'] @ motion))
        return out


def transform_msg(parent, child, matrix, stamp):
    """geometry_msgs/TransformStamped ``parent <- child`` from a (4, 4) matrix."""
    t = TransformStamped()
    t.header.frame_id, t.header.stamp, t.child_frame_id = parent, stamp, child
    x, y, z = (float(v) for v in matrix[:3, 3])
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = x, y, z
    qx, qy, qz, qw = (float(v) for v in Rotation.from_matrix(matrix[:3, :3]).as_quat())
    r = t.transform.rotation
    r.x, r.y, r.z, r.w = qx, qy, qz, qw
    return t


def file_uris(urdf_text):
    """The URDF with absolute mesh paths as ``file://`` URIs (graspq's combined URDF names
    meshes by absolute path, which RViz's and Foxglove's resource loaders do not take)."""
    robot = ET.fromstring(urdf_text)
    for mesh in robot.iter('mesh'):
        name = mesh.get('filename', '')
        if name.startswith('/'):
            mesh.set('filename', 'file://' + name)
    return ET.tostring(robot, encoding='unicode')


class RobotTfPublisher:
    """``/tf``, ``/tf_static`` and ``/robot_description`` of one robot on ``node``.

    Parameters
    ----------
    node : rclpy Node
    world_frame : str, the fixed frame the robot's root link stands on
    frame_prefix : str, prepended to every URDF link name
    """

    def __init__(self, node, world_frame='world', frame_prefix=''):
        self.node = node
        self.world_frame = world_frame
        self.prefix = frame_prefix
        self.kinematics = None
        self._tf = node.create_publisher(TFMessage, '/tf', TF_QOS)
        self._static = node.create_publisher(TFMessage, '/tf_static', LATCHED_QOS)
        self._description = node.create_publisher(String, '/robot_description', LATCHED_QOS)

    def set_robot(self, urdf_path, world_from_root=None):
        """Use the URDF at ``urdf_path``; publish its fixed joints, ``world <- root``
        ((4, 4), identity by default) and the description (latched)."""
        with open(urdf_path) as f:
            text = f.read()
        self.kinematics = UrdfKinematics(text)
        stamp = self.node.get_clock().now().to_msg()
        base = np.eye(4) if world_from_root is None else np.asarray(world_from_root, float)
        fixed = [(self.world_frame, self.prefix + self.kinematics.root, base)] + [
            (self.prefix + p, self.prefix + c, m) for p, c, m in self.kinematics.fixed()]
        self._static.publish(TFMessage(transforms=[transform_msg(p, c, m, stamp)
                                                   for p, c, m in fixed]))
        self._description.publish(String(data=file_uris(text)))

    def publish(self, positions, stamp):
        """The moving joints at ``positions`` (dict joint name -> value) on /tf, at ``stamp``."""
        if self.kinematics is None:
            return
        self._tf.publish(TFMessage(transforms=[
            transform_msg(self.prefix + p, self.prefix + c, m, stamp)
            for p, c, m in self.kinematics.moving(positions)]))

    def destroy(self):
        for pub in (self._tf, self._static, self._description):
            self.node.destroy_publisher(pub)
