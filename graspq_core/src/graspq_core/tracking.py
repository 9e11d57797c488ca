"""Simulated object tracking: the pose a depth tracker would report.

The thesis tracked objects with a depth camera and a particle filter (section 3.6); its error is of
the order of a few millimetres and a few hundredths of a radian. graspq models it as independent
Gaussian noise on the position (per axis) and a rotation by a Gaussian rotation vector.
"""

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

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

    pose : types.Pose
    noise : TrackingNoise
    rng : numpy.random.Generator
    """
    noise.validate()
    position = np.asarray(pose.position, float) + rng.normal(0.0, noise.position_std, 3)
    delta = Rotation.from_rotvec(rng.normal(0.0, noise.orientation_std, 3))
    quaternion = (delta * Rotation.from_quat(pose.quaternion)).as_quat()
    return Pose(position, quaternion, pose.frame_id)
