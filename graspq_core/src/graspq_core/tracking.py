"""Simulated object tracking: the pose a depth tracker would report.

The thesis tracked objects with a depth camera and a particle filter (section 3.6); its error is of
the order of a few millimetres and a few hundredths of a radian. graspq models it as independent
Gaussian noise on the position (per axis) and a rotation by a Gaussian rotation vector.
"""

from dataclasses import dataclass

import numpy as np

from graspq_core.errors import InputError
from graspq_core.types import Pose


@dataclass
class TrackingNoise:
    """Standard deviations of the tracking error.

    position_std : float, metres, per axis
    orientation_std : float, radians, per axis of the rotation vector
    """

    position_std: float = 0.003
    orientation_std: float = 0.02

    def validate(self):
        for name in ('position_std', 'orientation_std'):
            value = getattr(self, name)
            if not np.isfinite(value) or value < 0:
                raise InputError(f'{name} must be a finite number >= 0, got {value!r}')
        return self


def noisy_pose(pose, noise, rng):
    """Return ``pose`` perturbed by tracking noise (same frame).

    The position moves by a Gaussian offset per axis; the orientation turns by a rotation whose
    rotation vector is Gaussian per axis, applied in the frame of ``pose.frame_id``
    (``q' = dq * q``). Called for every sample of a try's recorded stream, so the quaternion
    product is written out rather than built through scipy.

    Parameters
    ----------
    pose : types.Pose
    noise : TrackingNoise
    rng : numpy.random.Generator, draws three position then three rotation values

    Returns
    -------
    types.Pose
    """
    noise.validate()
    position = np.asarray(pose.position, float) + rng.normal(0.0, noise.position_std, 3)
    rotvec = rng.normal(0.0, noise.orientation_std, 3)
    angle = float(np.linalg.norm(rotvec))
    axis = rotvec / angle if angle > 0 else np.zeros(3)
    dx, dy, dz = np.sin(angle / 2) * axis
    dw = np.cos(angle / 2)
    x, y, z, w = np.asarray(pose.quaternion, float)
    quaternion = np.array([dw * x + dx * w + dy * z - dz * y, dw * y - dx * z + dy * w + dz * x,
                           dw * z + dx * y - dy * x + dz * w, dw * w - dx * x - dy * y - dz * z])
    return Pose(position, quaternion, pose.frame_id)
