"""The robot interface the lift protocol is written against.

The ten steps (:mod:`graspq_core.execution.protocol`) only talk to a :class:`Robot`: move the
arm, close and open the hand, read the object's pose and the grasp's contacts, wait. One
implementation drives graspq's own pybullet world
(:class:`~graspq_core.execution.sim_robot.SimRobot`, the default for campaigns); others may drive
a real arm and hand through their controllers.

Frames: every pose is a (4, 4) float transform ``world <- frame`` in the robot's fixed frame
(``world``, z up, REP 103); the hand pose is the hand base frame (the hand URDF's root, +z the
approach). Times are seconds of the robot's clock (simulated seconds in simulation).
"""

from abc import ABC, abstractmethod
from typing import TYPE_CHECKING, Any

from graspq_core.errors import GraspqError

if TYPE_CHECKING:
    from graspq_core.hands.model import HandModel
    from graspq_core.objects.model import ObjectModel


class RobotFault(GraspqError):
    """The robot cannot go on with this try: feedback stopped, a motion timed out or was refused.

    The protocol ends the try Not valid with :attr:`reason` (a code of
    :data:`graspq_core.execution.protocol.REASONS`) after :meth:`Robot.halt`; the robot serves the
    next try as soon as it reports again.
    """

    def __init__(self, reason, message):
        super().__init__(message)
        self.reason = reason


class Robot(ABC):
    """An arm with a hand, a table and one object to grasp.

    Attributes
    ----------
    cfg : the execution settings (:func:`graspq_core.simulation.config.load_config`)
    obj : ObjectModel of the object on the table; hand : HandModel
    backend : str, 'sim' or the name of another backend (recorded with every try)
    joint_names : tuple of str, the hand joints, in the order of joint vectors
    """

    backend = 'abstract'

    if TYPE_CHECKING:
        # the attributes above, as every implementation has them: read-only properties
        @property
        def cfg(self) -> Any: ...

        @property
        def obj(self) -> 'ObjectModel': ...

        @property
        def hand(self) -> 'HandModel': ...

        @property
        def joint_names(self) -> tuple[str, ...]: ...

    # -- time ------------------------------------------------------------------------------
    @property
    @abstractmethod
    def clock(self):
        """float, s, the robot's time now."""

    @abstractmethod
    def wait(self, seconds):
        """Keep arm and hand where they are for ``seconds``."""

    # -- the scene -------------------------------------------------------------------------
    @abstractmethod
    def expected_object_pose(self, orientation_id):
        """(4, 4) float: where the object is expected to rest in stable pose ``orientation_id``
        before it is observed (the try's record starts from it)."""

    @abstractmethod
    def start_try(self, orientation_id, q_open):
        """Step 1: arm to its initial pose, hand open at ``q_open``, object resting in stable pose
        ``orientation_id`` and settled. Returns the object's pose then, (4, 4)."""

    @abstractmethod
    def object_pose(self):
        """(4, 4) float: world <- object, the object's current pose (the truth in simulation,
        the tracked pose on a real robot)."""

    @abstractmethod
    def estimate_object_pose(self, true_pose, rng):
        """Step 2: (4, 4) float, the tracker's estimate of the object pose, or None when none
        arrived. ``true_pose`` is what :meth:`start_try` returned; ``rng`` draws tracking
        noise where the robot simulates it."""

    # -- arm -------------------------------------------------------------------------------
    @abstractmethod
    def check_feasible(self, grasp, preshape, lift=0.0):
        """Step 3: can the arm reach ``grasp`` (4, 4; world <- hand base), its pre-grasp and its
        pose raised by ``lift`` m, clear of the table? Returns ``(reason, q_pre, q_grasp)``,
        reason one of 'ok', 'ik_failed', 'table_collision'
        (:func:`graspq_core.execution.feasibility.feasible`)."""

    @abstractmethod
    def move_joints(self, q):
        """Move the arm to joints ``q`` (7,) through free space (nothing is touched)."""

    @abstractmethod
    def move_line(self, start, goal, speed, watch=None):
        """Move the hand base along the straight line ``start`` -> ``goal`` ((4, 4) each) at
        ``speed`` m/s; ``watch(i)`` is called during the motion. Returns True when every
        waypoint was reachable."""

    @abstractmethod
    def hand_pose(self):
        """(4, 4) float: world <- hand base, where the hand is."""

    @abstractmethod
    def hand_target(self):
        """(4, 4) float: world <- hand base, where the arm holds the hand (its command)."""

    @abstractmethod
    def arm_joints(self):
        """(7,) float, rad, the arm joints now."""

    @abstractmethod
    def touches(self, what, distance=0.0, hand_only=False):
        """True when the hand (and, unless ``hand_only``, the arm) is within ``distance`` m of
        ``what`` ('object' or 'table')."""

    def halt(self):  # noqa: B027 - optional: only a robot that can fault has work to do
        """Stop the arm where it is and open the hand, after a :class:`RobotFault`; must not
        raise or wait for feedback. The simulation never faults: nothing to do."""

    def push_object(self, force):
        """Apply ``force`` ((3,) float, N, world frame) to the object's centre of mass until the
        next call (zeros: stop); the optional disturbance step. A real robot cannot push its
        object on command: it raises InputError unless overridden."""
        from graspq_core.errors import InputError
        raise InputError(f'{type(self).__name__} cannot apply a disturbance force; '
                         'turn protocol.disturbance.enabled off')

    # -- hand ------------------------------------------------------------------------------
    @abstractmethod
    def open_configuration(self, preshape):
        """(n,) float: the hand joints of a preshape (joint name -> value), open."""

    @abstractmethod
    def set_hand(self, q):
        """Put the hand joints at ``q`` (n,) through free space."""

    @abstractmethod
    def close_hand(self, q_open, max_time):
        """Step 5: close the hand by its rule until every joint meets its strain threshold
        (at most ``max_time`` s), then keep squeezing. Returns the closing's info dict."""

    @abstractmethod
    def open_hand(self, q_open, seconds):
        """Step 9: open the hand to ``q_open`` for ``seconds``."""

    @abstractmethod
    def hand_joints(self):
        """(n,) float, the hand joints now."""

    @abstractmethod
    def grasp_state(self, world_from_object):
        """The grasp as it is now: ``(contacts, joints, joint_positions)`` with contacts
        (types.Contact) and joints (types.Joint) in the object frame given by
        ``world_from_object`` and the hand's joint vector (n,)."""

    # -- the try's time series -------------------------------------------------------------
    @abstractmethod
    def start_stream(self, rate, rng):
        """Start sampling the try's time series at ``rate`` Hz; returns the dict the samples go
        into (the fields of :class:`graspq_core.bags.TryStream`: tracked_poses,
        true_object_poses, hand_poses, joint_states, each a list of (t, ...) tuples)."""

    @abstractmethod
    def stop_stream(self):
        """Stop sampling the time series."""
