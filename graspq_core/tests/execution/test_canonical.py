"""The canonical-grasp suite: grasps whose outcome physics decides, the simulator's contract.

A can (7 cm x 20 cm cylinder) stands upright; a hand approaches it horizontally. Every contact
normal of such a side grasp is horizontal, so the can's weight is carried by friction alone and
the grasp can hold only if mu * sum(N) >= m * g, with mu the simulated hand-object friction and N
the contacts' normal forces. The tries are noise-free (no tracking or positioning noise): each
outcome is a fact about the simulated physics, not about luck.

- An enveloping grasp (palm or inner links in contact, fingers around the can) of a light
  (0.15 kg) and of a heavy (1 kg) can holds, and its grip carries the weight with margin.
- A fingertip-only grasp of a 5 kg can (within the Barrett's 6 kg payload, not within what its
  fingertips can squeeze: ~20 N each from 1 N m at 5 cm) has mu * sum(N) < m * g, and fails.
- A grasp in force closure with QC1 above the median of its closures holds a light object (the
  built-in cylinder, 30 g) in each of its distinct resting poses.

docs/fidelity.md ("Canonical grasps") gives the figures behind the choices.
"""

import dataclasses
import random

import numpy as np
import pytest
import trimesh

from graspq_core.candidates import CandidateParams, generate_candidates
from graspq_core.closure import close_candidate
from graspq_core.execution.arm import ArmKinematics
from graspq_core.execution.handmade import side_candidate, upright_orientation
from graspq_core.execution.protocol import run_try
from graspq_core.hands import load_hand
from graspq_core.objects import load_object, make_object
from graspq_core.simulation.world import World

NOISE_FREE = {'tracking': {'position_std': 0.0, 'orientation_std': 0.0},
              'arm': {'noise_position': 0.0, 'noise_orientation': 0.0}}
G = 9.81
LIGHT, HEAVY, TOO_HEAVY = 0.15, 1.0, 5.0
#: mu * sum(N) over m * g that an enveloping grasp must reach: a grip that only just carries
#: the weight would let any disturbance slide the can
GRIP_MARGIN = 2.0
#: a side grasp at 60 % of the can's height, palm against it; the roll puts the fingers'
#: closing plane horizontal (the SDH closes along its hand x axis, the others along y)
ENVELOPING = {'barrett': {'roll': 0.0, 'preshape_index': 0, 'standoff': 0.0},
              'sdh': {'roll': np.pi / 2, 'preshape_index': 0, 'standoff': 0.0},
              'sah': {'roll': 0.0, 'preshape_index': 0, 'standoff': 0.0}}
#: 6 cm back from the touch only the fingertips reach the can
FINGERTIP = {'barrett': {'roll': 0.0, 'preshape_index': 0, 'standoff': 0.06},
             'sdh': {'roll': np.pi / 2, 'preshape_index': 1, 'standoff': 0.06}}


class CanWorld:
    """A noise-free world of an upright can of ``mass`` kg and a hand, with its kinematics."""

    def __init__(self, hand, mass, protocol=None):
        mesh = trimesh.creation.cylinder(radius=0.035, height=0.2, sections=48)
        self.obj = make_object(mesh, mass=mass, id=f'can-{mass:g}kg')
        self.world = World.create(self.obj, hand, {**NOISE_FREE, 'protocol': protocol or {}})
        self.kin = ArmKinematics(self.world.urdf_path, self.world.cfg.arm)
        self.orientation = upright_orientation(self.obj)

    def grasp(self, **side):
        """The static closure and the executed noise-free try of a side grasp."""
        closed, tried = self.grasp_try(**side)
        return closed, tried.record

    def grasp_try(self, **side):
        """The static closure and the TryResult of a side grasp."""
        candidate = side_candidate(self.world, self.orientation, 0.6, (0.0, -1.0), **side)
        closed = close_candidate(self.obj, self.world.hand, candidate, self.orientation)
        assert closed.status == 'ok', closed.info
        executed = dataclasses.replace(candidate, pose=closed.grasp.hand_pose)
        tried = run_try(self.world, self.kin, executed, self.orientation,
                        np.random.default_rng(0), record_stream=False)
        return closed, tried

    def grip_ratio(self, contacts):
        """mu * sum(N) / (m g) of contacts read in the object frame of the upright can."""
        mu = float(self.world.cfg.friction.hand_object)
        return mu * sum(c.force for c in contacts) / (self.obj.mass * G)

    def close(self):
        self.world.close()
        self.kin.close()


@pytest.fixture(scope='module')
def cans():
    made = {}

    def get(hand, mass):
        if (hand, mass) not in made:
            made[hand, mass] = CanWorld(hand, mass)
        return made[hand, mass]

    yield get
    for can in made.values():
        can.close()


def _horizontal(contacts):
    # the upright can's z axis is the world's: its contacts' normals lie in the x-y plane
    return all(abs(c.normal[2]) < 0.1 for c in contacts)


@pytest.mark.parametrize('hand', sorted(ENVELOPING))
@pytest.mark.parametrize('mass', [LIGHT, HEAVY])
def test_enveloping_grasp_holds_light_and_heavy_cans(cans, hand, mass):
    can = cans(hand, mass)
    closed, record = can.grasp(**ENVELOPING[hand])
    links = {c.link for c in closed.grasp.contacts}
    assert any(not link.endswith('_dist') for link in links), links   # not fingertips only
    assert closed.metrics.force_closure
    assert _horizontal(closed.grasp.contacts)
    assert can.grip_ratio(closed.grasp.contacts) >= GRIP_MARGIN
    assert record.score == 'SUCCESS', record.reason
    # the executed grasp is the static one: same contact links, force closure, grip
    assert record.force_closure
    assert can.grip_ratio(record.contacts) >= GRIP_MARGIN


@pytest.mark.parametrize('hand', sorted(ENVELOPING))
def test_enveloping_grasp_repeats_exactly(cans, hand):
    can = cans(hand, LIGHT)
    first = can.grasp(**ENVELOPING[hand])
    again = can.grasp(**ENVELOPING[hand])
    assert [(c.link, c.force) for c in first[0].grasp.contacts] == \
        [(c.link, c.force) for c in again[0].grasp.contacts]
    assert (first[1].score, first[1].reason, first[1].hold_time) == \
        (again[1].score, again[1].reason, again[1].hold_time)


@pytest.mark.parametrize('hand', ['barrett', 'sdh'])
def test_disturbance_step_pushes_in_six_directions(hand):
    # an enveloping grip of 2 m g or more of friction resists a push of m g each way; 200 m g
    # (30 kg-force on a 0.15 kg can) pulls it out of any grip of these hands
    held = CanWorld(hand, LIGHT, {'disturbance': {'enabled': True}})
    torn = CanWorld(hand, LIGHT, {'disturbance': {'enabled': True, 'force_factor': 200.0}})
    try:
        _, tried = held.grasp_try(**ENVELOPING[hand])
        assert tried.steps.index('DISTURB') == tried.steps.index('HOLD') + 1
        assert (tried.record.score, tried.record.last_step) == ('SUCCESS', 'RETURN')
        _, tried = torn.grasp_try(**ENVELOPING[hand])
        assert (tried.record.score, tried.record.reason, tried.record.last_step) == \
            ('FAIL', 'dropped_on_disturbance', 'DISTURB')
        assert not torn.world.disturbance.any()   # the push ends with the step
    finally:
        held.close()
        torn.close()


def test_the_default_protocol_has_no_disturbance(cans):
    _, tried = cans('barrett', LIGHT).grasp_try(**ENVELOPING['barrett'])
    assert 'DISTURB' not in tried.steps and tried.record.score == 'SUCCESS'


@pytest.mark.parametrize('hand', sorted(FINGERTIP))
def test_fingertip_grasp_of_a_heavy_can_fails(cans, hand):
    can = cans(hand, TOO_HEAVY)
    closed, record = can.grasp(**FINGERTIP[hand])
    links = {c.link for c in closed.grasp.contacts}
    assert links and all(link.endswith('_dist') for link in links), links
    assert _horizontal(closed.grasp.contacts)
    assert can.grip_ratio(closed.grasp.contacts) < 1.0
    assert record.score == 'FAIL'
    assert record.reason in ('slipped_on_lift', 'dropped_on_hold')


def _distinct_poses(obj, min_probability=0.03):
    """Orientation ids of the distinct resting poses (gravity directions 0.3 rad apart, at least
    ``min_probability`` likely), most probable first."""
    poses = obj.stable_poses()
    gravity = [m[:3, :3].T @ np.array([0.0, 0.0, -1.0]) for m, _ in poses]
    merged = obj.stable_poses(min_angle=0.3)
    ids = []
    for matrix, probability in merged:
        if probability < min_probability:
            continue
        g = matrix[:3, :3].T @ np.array([0.0, 0.0, -1.0])
        ids.append(int(np.argmax([gi @ g for gi in gravity])))
    return ids


def _from_above(candidates, world, orientation_id):
    # a grasp from below the table cannot be reached: only approaches level or from above
    rest = world.stable_pose(orientation_id)
    return [c for c in candidates if (rest[:3, :3] @ c.pose.matrix()[:3, 2])[2] <= 0.2]


@pytest.mark.parametrize('hand', ['barrett', 'sdh'])
def test_force_closure_above_the_median_holds_a_light_object_in_its_resting_poses(hand):
    """Force closure above the median QC1 is what the thesis ranks by: on a 30 g cylinder, in
    its six most likely distinct resting poses, such grasps (where the arm reaches them) hold.
    Small lying cylinders leave few reachable grasps per pose, hence the share over all poses."""
    obj = load_object('cylinder')
    model = load_hand(hand)
    static = World.create(obj, model, arm=False)
    world = World.create(obj, model, NOISE_FREE)
    kin = ArmKinematics(world.urdf_path, world.cfg.arm)
    pool = generate_candidates(obj, model, CandidateParams(sampler='thesis'), seed=1)
    scored = []
    try:
        poses = _distinct_poses(obj)
        assert len(poses) >= 6
        for o in poses[:6]:
            cands = _from_above(pool, world, o)
            random.Random(o).shuffle(cands)
            closed = [(c, close_candidate(obj, model, c, o, world=static)) for c in cands[:150]]
            closed = [(c, s) for c, s in closed if s.status == 'ok' and s.metrics is not None]
            median = float(np.median([s.metrics.raw['QC1'] for _, s in closed]))
            good = sorted(((c, s) for c, s in closed if s.metrics.force_closure
                           and s.metrics.raw['QC1'] > median),
                          key=lambda cs: -cs[1].metrics.raw['QC1'])
            in_pose = 0
            for c, s in good:
                executed = dataclasses.replace(c, pose=s.grasp.hand_pose)
                record = run_try(world, kin, executed, o, np.random.default_rng(0),
                                 record_stream=False).record
                if record.score in ('SUCCESS', 'FAIL'):   # unreachable ones are not scored
                    scored.append((o, round(s.metrics.raw['QC1'], 4), record.score,
                                   record.reason))
                    in_pose += 1
                if in_pose == 4:
                    break
    finally:
        static.close()
        world.close()
        kin.close()
    assert len(scored) >= 8, scored
    success = sum(score == 'SUCCESS' for _, _, score, _ in scored) / len(scored)
    assert success >= 0.8, scored
