"""The arm with the hand on its flange as one URDF: pybullet_data's KUKA iiwa plus a graspq hand.

Joining the two files with a fixed joint (rather than holding a separate hand body with a
``JOINT_FIXED`` constraint) makes the mount exactly rigid in pybullet's reduced-coordinate
solver, so a heavy object cannot make the hand sag or wobble on its flange, and one body steps
faster than two bodies and a constraint.

Mount (``docs/execution.md``): hand base frame = ``lbr_iiwa_link_7`` x translation
``(0, 0, flange + adapter)`` x rotation ``yaw`` about z; the hand's +z (approach) continues the
flange's +z. The pybullet iiwa model has no flange link, so the iiwa14 media flange (0.045 m) and an
adapter plate are one offset.
"""

import hashlib
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from graspq_core.errors import InputError

ARM_URDF = 'kuka_iiwa/model.urdf'
ARM_JOINTS = tuple(f'lbr_iiwa_joint_{i}' for i in range(1, 8))
FLANGE_LINK = 'lbr_iiwa_link_7'
MOUNT_JOINT = 'graspq_hand_mount'


def arm_urdf_path():
    """Path of pybullet_data's KUKA iiwa URDF."""
    import pybullet_data
    return Path(pybullet_data.getDataPath()) / ARM_URDF


def mount_matrix(flange, adapter, yaw):
    """(4, 4) float: transform ``lbr_iiwa_link_7`` <- hand base frame.

    Parameters
    ----------
    flange, adapter : float, metres along the link-7 z axis
    yaw : float, radians about that axis
    """
    c, s = np.cos(yaw), np.sin(yaw)
    matrix = np.eye(4)
    matrix[:2, :2] = [[c, -s], [s, c]]
    matrix[2, 3] = float(flange) + float(adapter)
    return matrix


def _absolute_meshes(root, folder):
    for mesh in root.iter('mesh'):
        name = mesh.get('filename', '')
        if name and not name.startswith(('/', 'package://')):
            mesh.set('filename', str((Path(folder) / name).resolve()))


def combined_urdf_text(hand, flange=0.045, adapter=0.015, yaw=0.0):
    """URDF text of the iiwa with ``hand`` fixed on its flange.

    Parameters
    ----------
    hand : hands.HandModel
    flange, adapter : float, m; yaw : float, rad (see :func:`mount_matrix`)

    Returns
    -------
    str
    """
    arm_path = arm_urdf_path()
    arm = ET.parse(arm_path).getroot()
    try:
        hand_root = ET.parse(hand.urdf_path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise InputError(f'cannot read hand URDF {hand.urdf_path}: {exc}') from None
    _absolute_meshes(arm, arm_path.parent)
    _absolute_meshes(hand_root, Path(hand.urdf_path).parent)
    arm_links = {el.get('name') for el in arm.findall('link')}
    clash = arm_links & {el.get('name') for el in hand_root.findall('link')}
    if clash:
        raise InputError(f'hand {hand.name} reuses link names of the arm: {sorted(clash, key=str)}')
    arm.set('name', f'iiwa_{hand.name}')
    known_materials = {el.get('name') for el in arm.findall('material')}
    for el in hand_root:
        if el.tag == 'material' and el.get('name') in known_materials:
            continue
        arm.append(el)
    joint = ET.SubElement(arm, 'joint', name=MOUNT_JOINT, type='fixed')
    ET.SubElement(joint, 'parent', link=FLANGE_LINK)
    ET.SubElement(joint, 'child', link=hand.root_link)
    ET.SubElement(joint, 'origin', xyz=f'0 0 {float(flange) + float(adapter):.6f}',
                  rpy=f'0 0 {float(yaw):.6f}')
    return ET.tostring(arm, encoding='unicode')


def combined_urdf(hand, flange=0.045, adapter=0.015, yaw=0.0):
    """Path of a cached combined URDF (see :func:`combined_urdf_text`), written when absent."""
    from graspq_core.objects.cache import cache_dir
    text = combined_urdf_text(hand, flange, adapter, yaw)
    key = hashlib.sha1(text.encode()).hexdigest()[:16]
    path = cache_dir() / f'iiwa_{hand.name}_{key}.urdf'
    if not path.exists():
        tmp = path.with_suffix(f'.{np.random.randint(1 << 30)}.tmp')
        tmp.write_text(text)
        tmp.replace(path)
    return path
