"""The four-finger SAH-like hand: URDF, limits, the coupled closing rule, closing on a sphere."""

import numpy as np
import pybullet as pb
import pytest
import trimesh

from graspq_core.candidates import CandidateParams, generate_candidates
from graspq_core.closure import ClosureSettings, close_candidate, close_hand
from graspq_core.hands import list_hands, load_hand
from graspq_core.hands.bullet import HandBody
from graspq_core.hands.rules import build_motors
from graspq_core.objects import make_object

FINGERS = ('index', 'middle', 'ring', 'thumb')


@pytest.fixture
def client():
    c = pb.connect(pb.DIRECT)
    yield c
    pb.disconnect(c)


def test_sah_is_discovered_with_the_published_structure():
    assert 'sah' in list_hands()
    hand = load_hand('sah')
    # four fingers x four joints + the thumb opposition (the palm DoF): 13 DoF + 4 coupled distals
    assert len(hand.joint_names) == 17
    assert set(hand.mimic) == {f'{f}_dist_joint' for f in FINGERS}
    lengths = {j.name: j.xyz[0] for j in hand.urdf_joints}
    assert lengths['index_med_joint'] == pytest.approx(0.075)   # DLR Hand II proximal link
    assert lengths['index_dist_joint'] == pytest.approx(0.040)  # medial link
    assert hand.area_max > 0 and hand.volume_max > 0
    for shape in hand.preshapes:
        for joint, value in shape.items():
            lower, upper = hand.limits[joint]
            assert lower - 1e-9 <= value <= upper + 1e-9
        for f in FINGERS:
            assert shape[f'{f}_dist_joint'] == shape[f'{f}_med_joint']


def test_sah_urdf_loads_and_pybullet_enforces_the_limits(client):
    hand = load_hand('sah')
    hb = HandBody(hand, client)
    hb.reset(hand.preshapes[0])
    for targets in (hb.upper + 1.0, hb.lower - 1.0):
        for _ in range(240):
            hb.command(targets, np.full(len(targets), 50.0))
            pb.stepSimulation(physicsClientId=client)
        q = hb.positions()
        assert np.all(q <= hb.upper + 0.02)
        assert np.all(q >= hb.lower - 0.02)


def test_coupled_rule_moves_the_distal_with_the_medial():
    hand = load_hand('sah')
    motors = {m['name']: m for m in build_motors(hand)}
    assert set(motors) == {f'{f}_{k}' for f in FINGERS for k in ('prox', 'med')}
    client = pb.connect(pb.DIRECT)
    hb = HandBody(hand, client)   # alone in its client: a free closing
    q0 = hb.reset(hand.preshapes[0])
    trace = []
    close_hand(hb, q0, ClosureSettings(), trace)
    pb.disconnect(client)
    q = trace[-1][0]
    med, dist = hb.column('middle_med_joint'), hb.column('middle_dist_joint')
    assert q[med] - q0[med] > 1.0            # the finger closed
    assert q[dist] - q0[dist] == pytest.approx(q[med] - q0[med], abs=0.06)
    opp = hb.column('thumb_opp_joint')
    assert q[opp] == pytest.approx(q0[opp], abs=0.02)   # held at its preshape


def test_sah_closes_on_a_can_with_its_fingers():
    # a can standing on the table (a sphere would roll away from the first finger)
    sphere = make_object(trimesh.creation.cylinder(radius=0.035, height=0.12, sections=32),
                         density=500.0, id='test_can')
    hand = load_hand('sah')
    cands = generate_candidates(
        sphere, hand, CandidateParams(sampler='thesis', max_candidates=48), seed=0)
    links, best = set(), 0
    for cand in cands:
        result = close_candidate(sphere, hand, cand)   # the sphere resting on the table
        if result.status != 'ok':
            continue
        touched = {c.link for c in result.grasp.contacts}
        links |= touched
        fingers = {f for f in FINGERS if any(link.startswith(f) for link in touched)}
        best = max(best, len(fingers))
        assert result.metrics is not None
    assert best >= 2                                  # some grasp uses two or more fingers
    assert any(link.startswith('thumb') for link in links)
    assert links <= {link for link in hand.link_chains}
