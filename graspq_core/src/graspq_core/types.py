"""Plain data types shared across graspq_core.

Units are SI (metres, radians, kilograms, newtons). Every pose names its frame. Quaternions are
``(x, y, z, w)``, the order of ROS messages and of ``scipy.spatial.transform.Rotation``.
"""

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from graspq_core.constants import GRASP_CLASSES, PROTOCOL_STEPS, SCORES  # noqa: F401 (re-exported)


@dataclass
class Pose:
    """A rigid transform: ``frame_id`` <- body.

    position : (3,) float, metres, in ``frame_id``
    quaternion : (4,) float, (x, y, z, w), unit
    """

    position: np.ndarray
    quaternion: np.ndarray
    frame_id: str = 'world'

    @classmethod
    def identity(cls, frame_id: str = 'world') -> 'Pose':
        return cls(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), frame_id)

    def matrix(self) -> np.ndarray:
        """(4, 4) float homogeneous transform."""
        from scipy.spatial.transform import Rotation
        m = np.eye(4)
        m[:3, :3] = Rotation.from_quat(self.quaternion).as_matrix()
        m[:3, 3] = self.position
        return m

    def compose(self, child: 'Pose') -> 'Pose':
        """The pose ``child`` (given in this pose's body frame) expressed in ``self.frame_id``."""
        return Pose.from_matrix(self.matrix() @ child.matrix(), self.frame_id)

    def inverse(self, frame_id: str) -> 'Pose':
        """The inverse transform, named as being in ``frame_id`` (this pose's body frame)."""
        return Pose.from_matrix(np.linalg.inv(self.matrix()), frame_id)

    @classmethod
    def from_matrix(cls, matrix: ArrayLike, frame_id: str = 'world') -> 'Pose':
        from scipy.spatial.transform import Rotation
        matrix = np.asarray(matrix, dtype=float)
        return cls(matrix[:3, 3].copy(), Rotation.from_matrix(matrix[:3, :3]).as_quat(), frame_id)


@dataclass
class Contact:
    """One point contact between a hand link and the object.

    point : (3,) float, metres
    normal : (3,) float, unit, pointing **into** the object
    link : name of the hand link that touches
    joints : indices (into the hand's joint list) of the joints whose motion moves this contact
    """

    point: np.ndarray
    normal: np.ndarray
    link: str = ''
    joints: tuple = ()
    force: float = 0.0


@dataclass
class Joint:
    """One hand joint as the metrics see it, in the same frame as the contacts.

    origin : (3,) float, metres, a point on the joint axis
    axis : (3,) float, unit
    position, lower, upper : float, radians (revolute) or metres (prismatic)
    """

    name: str
    type: str
    origin: np.ndarray
    axis: np.ndarray
    position: float
    lower: float
    upper: float


@dataclass
class Grasp:
    """The result of closing a hand on an object: contacts and the hand configuration.

    hand_pose : pose of the hand's palm frame in the object (or world) frame
    joint_names / joint_positions : the hand's actuated joints after closing, radians
    """

    contacts: list = field(default_factory=list)
    joints: list = field(default_factory=list)
    hand_pose: Pose | None = None
    joint_names: tuple = ()
    joint_positions: np.ndarray | None = None



@dataclass
class ExperimentalGrasp:
    """One executed try of a candidate (thesis 5.5.1), the core twin of
    graspq_msgs/ExperimentalGrasp.

    gravity : (3,) float, unit gravity direction in the object frame
    object_mass : kg; object_volume : m^3; lift_height : m; hold_time : s
    estimated_object_pose / true_object_pose / hand_pose : Pose in the world frame; the true
        object pose and the hand pose are those of the closed grasp (step 5), or of step 1 /
        step 3's plan for a try that ended before closing
    joint_names / joint_positions : hand joints at closure, radians or metres
    contacts : list[Contact] at closure, in the object frame
    metrics : dict metric name -> raw value (NaN undefined); metrics_normalized likewise
    score : one of SCORES; last_step : one of PROTOCOL_STEPS; reason : reason code
    stamp : float, seconds (simulation time of the try's end)
    """

    try_id: str
    candidate_id: str
    cluster_id: str
    group_id: str
    try_index: int
    object_id: str
    variant: str
    hand: str
    object_mass: float
    object_volume: float
    orientation_id: int
    gravity: np.ndarray
    estimated_object_pose: Pose
    true_object_pose: Pose
    hand_pose: Pose
    joint_names: tuple = ()
    joint_positions: np.ndarray | None = None
    contacts: list = field(default_factory=list)
    metrics: dict = field(default_factory=dict)
    metrics_normalized: dict = field(default_factory=dict)
    normalization_id: str = ''
    force_closure: bool = False
    score: str = 'UNKNOWN'
    reason: str = ''
    last_step: str = 'NONE'
    lift_height: float = 0.0
    hold_time: float = 0.0
    stamp: float = 0.0
