"""Settings and results of closing a hand on an object."""

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from graspq_core.types import Grasp

if TYPE_CHECKING:
    from graspq_core.metrics.evaluate import MetricResult

STATUSES = ('ok', 'in_collision', 'no_contact')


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
    speed_scale : float, closing speed as a multiple of the hand's ``closing.speed``
    contact_regions : bool, read every touching link's whole contact region, not only Bullet's
        manifold points (:mod:`graspq_core.closure.regions`)
    region_tol : float, m, a link's surface points at most this farther out than its deepest
        point belong to its contact region

    :meth:`from_config` reads them from the simulation settings (``closure`` section, ``physics``,
    ``protocol.close_max_time`` and ``protocol.contact_distance``): the values every closing uses.
    """

    dt: float = 1.0 / 240.0
    solver_iterations: int = 100
    settle_steps: int = 12
    max_time: float = 2.0
    penetration_tol: float = 5e-4
    contact_tol: float = 2e-3
    merge_radius: float = 3e-3
    approach: str = 'contact'
    retreat: float = 0.25
    speed_scale: float = 1.0
    contact_regions: bool = False
    region_tol: float = 2e-4

    @classmethod
    def from_config(cls, cfg):
        """The settings of a simulation config
        (:func:`graspq_core.simulation.config.load_config`)."""
        c = cfg.closure
        return cls(dt=float(cfg.physics.timestep),
                   solver_iterations=int(cfg.physics.solver_iterations),
                   settle_steps=int(c.settle_steps), max_time=float(cfg.protocol.close_max_time),
                   penetration_tol=float(c.penetration_tol),
                   contact_tol=float(cfg.protocol.contact_distance),
                   merge_radius=float(c.merge_radius), approach=str(c.approach),
                   retreat=float(c.retreat), speed_scale=float(c.speed_scale),
                   contact_regions=bool(c.get('contact_regions', False)),
                   region_tol=float(c.get('region_tol', 2e-4)))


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
    grasp: Grasp | None = None
    metrics: 'MetricResult | None' = None
    steps: int = 0
    info: dict = field(default_factory=dict)
