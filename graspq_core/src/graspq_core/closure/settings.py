"""Settings and results of closing a hand on an object."""

from dataclasses import dataclass, field

from graspq_core.types import Grasp

STATUSES = ('ok', 'in_collision', 'no_contact')
#: Closing speed of the static closure's default scene, as a multiple of the hand's speed.
STATIC_SPEED_SCALE = 2.0


@dataclass
class ClosureSettings:
    """Simulation settings of the closure.

    dt : float, s, physics time step
    solver_iterations : int
    settle_steps : int, steps simulated after every motor stalled
    max_time : float, s, simulated time cap of one closing
    penetration_tol : float, m, depth beyond which the start pose counts as in collision
    contact_tol : float, m, largest signed distance still read as a contact
    merge_radius : float, m, contacts on one link closer than this are merged into one
    approach : 'contact' | 'pose'. 'contact' (OpenRAVE's grasper, the thesis's generator): the
        hand moves along its approach axis from behind the candidate pose until it first touches
        the object, then backs off by the candidate's standoff; 'pose': the pose is used as given
    retreat : float, m, how far behind the candidate pose the 'contact' approach starts
    speed_scale : float, closing speed as a multiple of the hand's ``closing.speed``. 1 here (the
        real speed, for closing on a free object); the static closure's default scene uses
        :data:`STATIC_SPEED_SCALE`: the object is fixed, so closing is quasi-static and a faster
        close changes little but costs less
    """

    dt: float = 1.0 / 240.0
    solver_iterations: int = 20
    settle_steps: int = 4
    max_time: float = 3.0
    penetration_tol: float = 5e-4
    contact_tol: float = 1e-3
    merge_radius: float = 1e-2
    approach: str = 'contact'
    retreat: float = 0.25
    speed_scale: float = 1.0


@dataclass
class ClosureResult:
    """Outcome of one closing.

    status : 'ok' | 'in_collision' | 'no_contact'
    grasp : types.Grasp (object frame) or None when in collision
    metrics : metrics.MetricResult or None (metrics unavailable, or no grasp)
    steps : int, simulation steps used
    info : dict, e.g. per-motor stage reached and 'timeout'
    """

    status: str
    grasp: Grasp = None
    metrics: object = None
    steps: int = 0
    info: dict = field(default_factory=dict)


def default_settings():
    """The static closure's settings: :class:`ClosureSettings` at :data:`STATIC_SPEED_SCALE`."""
    return ClosureSettings(speed_scale=STATIC_SPEED_SCALE)
