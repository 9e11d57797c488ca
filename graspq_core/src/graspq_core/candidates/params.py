"""What a candidate is and the settings that make them (both samplers)."""

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from graspq_core.errors import InputError
from graspq_core.types import Pose

#: how the thesis sampler draws its approaches
METHODS = ('rays', 'random')
#: the candidate samplers: ``table`` (an object resting on a support; :mod:`.table`) and
#: ``thesis`` (approach rays, thesis 3.4; :mod:`.thesis`)
SAMPLERS = ('table', 'thesis')
#: m, the thesis's standoffs theta (Table 4.2)
THESIS_STANDOFFS = (0.01, 0.02)
#: m, the table sampler's back-offs after the approach touched: palm on the object, and 1 cm off
TABLE_STANDOFFS = (0.0, 0.01)


@dataclass
class CandidateParams:
    """Parameters of candidate generation, for either sampler.

    ``sampler='table'`` (the default: an object resting on a support, :mod:`.table`) reads
    ``max_candidates``, ``up``, ``standoffs`` and the ``support_margin`` ... ``roll_offsets``
    fields; ``sampler='thesis'`` (:mod:`.thesis`) reads the rest, whose defaults are the thesis's
    Table 4.2.

    Attributes
    ----------
    delta : float, m, grid spacing on the bounding-box faces
    alpha_max : float, rad, largest angle between approach direction and inward surface normal
    sampler : {'table', 'thesis'}
    standoffs : tuple of float or None, m: thesis, palm surface to surface point along the
        approach ray (theta; None: Table 4.2's 0.01, 0.02); table, how far the hand backs off
        after its approach touched the object (None: 0 and 0.01)
    rolls : tuple of float, rad, hand rotations about the approach axis (N_r); Table 4.2 lists
        both 0 and 2 pi, which are the same pose and are kept as the thesis did
    max_candidates : int or None, cap; a larger set is subsampled uniformly without replacement
    method : {'rays', 'random'}
    n_directions : int, approach directions per surface point for 'rays' (1 when alpha_max == 0)
    margin : float, m, ray origins lie this far outside the bounding box
    up : (3,) float or None, the support's upward normal in the object frame (the object rests
        on a table); when given, approach directions rising more than ``max_rise`` (their
        component along ``up``) are not generated: no hand comes from under the table
    max_rise : float in [-1, 1], the largest upward component of a unit approach direction
        with ``up`` (0.2: up to ~11.5 degrees above horizontal)
    support_margin : float, m (table): no link of the pre-grasp hand comes closer to the support
        plane than this, along the whole approach
    pregrasp_clearance : tuple of float, m (table): the pre-grasp opens this much wider than the
        object on each side of it (one pre-grasp per value: snug and wide)
    n_azimuths : int (table): approach directions around the object, from its principal axes on
    elevations : tuple of float, rad (table): approach directions below the horizontal (0: from
        the side, pi/2: from above)
    heights : tuple of float in (0, 1) (table): where on the object's height side approaches aim
    roll_offsets : tuple of float, rad (table): rolls about the approach added to the one that
        aligns the fingers' closing with the object's principal axes
    """

    sampler: str = 'table'
    delta: float = 0.01
    alpha_max: float = np.pi / 3
    standoffs: tuple | None = None
    rolls: tuple = (0.0, np.pi / 2, np.pi, 3 * np.pi / 2, 2 * np.pi)
    max_candidates: int = 1000
    method: str = 'rays'
    n_directions: int = 8
    margin: float = 0.01
    up: tuple | None = None
    max_rise: float = 0.2
    support_margin: float = 0.005
    pregrasp_clearance: tuple = (0.015, 0.035)
    n_azimuths: int = 12
    elevations: tuple = (0.0, np.pi / 3, np.pi / 2)
    heights: tuple = (0.3, 0.6, 0.9)
    roll_offsets: tuple = (0.0, np.pi / 9, -np.pi / 9)

    def standoff_values(self):
        """The standoffs the sampler uses (m): as given, or its default."""
        if self.standoffs is not None:
            return tuple(float(v) for v in self.standoffs)
        return THESIS_STANDOFFS if self.sampler == 'thesis' else TABLE_STANDOFFS

    def validate(self):
        """Raise :class:`InputError` on an out-of-range parameter; return self."""
        if self.sampler not in SAMPLERS:
            raise InputError(f'unknown candidate sampler {self.sampler!r} '
                             f'(known: {", ".join(SAMPLERS)})')
        if not (np.isfinite(self.delta) and self.delta > 0):
            raise InputError(f'delta must be a positive length in metres, got {self.delta}')
        if not 0 <= self.alpha_max <= np.pi / 2:
            raise InputError(f'alpha_max must be in [0, pi/2] rad, got {self.alpha_max}')
        standoffs = self.standoff_values()
        if len(standoffs) == 0 or min(standoffs) < 0:
            raise InputError('standoffs must be a non-empty list of non-negative distances')
        if not (np.isfinite(self.support_margin) and 0 <= self.support_margin <= 0.1):
            raise InputError(f'support_margin must be in [0, 0.1] m, got {self.support_margin}')
        if not self.pregrasp_clearance or min(self.pregrasp_clearance) < 0:
            raise InputError('pregrasp_clearance must be a non-empty list of non-negative m')
        if int(self.n_azimuths) < 1 or not self.elevations or not self.heights:
            raise InputError('n_azimuths, elevations and heights must not be empty')
        if not all(0 <= e <= np.pi / 2 + 1e-4 for e in self.elevations):
            raise InputError('elevations must be in [0, pi/2] rad below the horizontal')
        if not all(0 < h < 1 for h in self.heights):
            raise InputError('heights are fractions of the object height, in (0, 1)')
        if len(self.rolls) == 0:
            raise InputError('rolls must be a non-empty list of angles')
        if self.max_candidates is not None and int(self.max_candidates) < 1:
            raise InputError(f'max_candidates must be at least 1, got {self.max_candidates}')
        if self.method not in METHODS:
            raise InputError(f'unknown candidate method {self.method!r} (known: rays, random)')
        if int(self.n_directions) < 1:
            raise InputError(f'n_directions must be at least 1, got {self.n_directions}')
        if self.up is not None:
            up = np.asarray(self.up, dtype=float)
            if up.shape != (3,) or not np.all(np.isfinite(up)) or np.linalg.norm(up) < 1e-9:
                raise InputError(f'up must be a non-zero 3-vector, got {self.up!r}')
            self.up = tuple(float(v) for v in up / np.linalg.norm(up))
        if not -1.0 <= float(self.max_rise) <= 1.0:
            raise InputError(f'max_rise must be in [-1, 1], got {self.max_rise}')
        return self


@dataclass
class Candidate:
    """One grasp hypothesis (see ``docs/contracts.md``).

    pose : hand base frame in the object frame (``frame_id='object'``), +z = approach direction
    approach : dict with ray_origin (3,), surface_point (3,), surface_normal (3,) (outward),
        direction (3,), alpha, standoff, roll
    """

    id: str
    object_id: str
    hand: str
    pose: Pose
    preshape: dict
    preshape_index: int
    approach: dict = field(default_factory=dict)

    def as_row(self):
        """The candidate's columns of ``candidates.csv`` (ids, pose, preshape, approach)."""
        row: dict[str, Any] = {'candidate_id': self.id, 'object_id': self.object_id,
                               'hand': self.hand}
        row.update(zip(('pose_x', 'pose_y', 'pose_z'), map(float, self.pose.position)))
        row.update(zip(('pose_qx', 'pose_qy', 'pose_qz', 'pose_qw'),
                       map(float, self.pose.quaternion)))
        row['preshape_index'] = self.preshape_index
        row.update({key: self.approach[key] for key in ('alpha', 'standoff', 'roll')})
        return row
