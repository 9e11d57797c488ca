"""Closing rules: Barrett breakaway coupling, mirrored spread/rotation, independent SDH joints."""

import numpy as np
import pybullet as pb
import pytest

from graspq_core.closure import ClosureSettings, close_hand
from graspq_core.errors import InputError
from graspq_core.hands import load_hand
from graspq_core.hands.bullet import HandBody
from graspq_core.hands.rules import build_motors


@pytest.fixture
def client():
    c = pb.connect(pb.DIRECT)
    pb.setGravity(0, 0, 0, physicsClientId=c)
    yield c
    pb.disconnect(c)


def _free_close(name, client, preshape_index=0):
    hand = load_hand(name)
    hb = HandBody(hand, client)
    q0 = hb.reset(hand.preshapes[preshape_index])
    trace = []
    close_hand(hb, q0, ClosureSettings(), trace=trace)
    return hand, hb, q0, trace


def test_barrett_rule_has_one_motor_per_finger_with_breakaway():
    motors = build_motors(load_hand('barrett'))
    assert [m['name'] for m in motors] == ['f1', 'f2', 'f3']
    first, second = motors[0]['stages']
    assert first['drive'] == {'f1_med_joint': 1.0, 'f1_dist_joint': pytest.approx(1 / 3, rel=1e-4)}
    assert first['next_when_blocked'] == 'f1_med_joint'
    assert list(second['drive']) == ['f1_dist_joint'] and 'f1_med_joint' in second['hold']


def test_barrett_distal_turns_a_third_of_the_proximal_before_breakaway(client):
    hand, hb, q0, trace = _free_close('barrett', client)
    names = list(hand.joint_names)
    checked = 0
    for q, stages in trace:
        for k, finger in enumerate(('f1', 'f2', 'f3')):
            if stages[k] == 0:
                med_i = names.index(f'{finger}_med_joint')
                dist_i = names.index(f'{finger}_dist_joint')
                med, dist = q[med_i] - q0[med_i], q[dist_i] - q0[dist_i]
                assert dist == pytest.approx(med / 3, abs=0.02)
                checked += 1
    assert checked > 50
    # in free space every proximal reaches its limit, then the distal closes alone to its own
    q_end = trace[-1][0]
    assert q_end[names.index('f1_med_joint')] == pytest.approx(2.443, abs=0.03)
    assert q_end[names.index('f1_dist_joint')] == pytest.approx(0.838, abs=0.03)


@pytest.mark.parametrize('index', [1, 3])
def test_barrett_spread_stays_equal_and_fixed_while_closing(client, index):
    hand, hb, q0, trace = _free_close('barrett', client, index)
    names = list(hand.joint_names)
    f1, f2 = names.index('f1_spread'), names.index('f2_spread')
    for q, _ in trace:
        assert q[f1] == pytest.approx(q[f2], abs=1e-3)
        assert q[f1] == pytest.approx(q0[f1], abs=1e-3)


def test_sdh_rotation_is_mirrored_and_joints_close_independently(client):
    hand, hb, q0, trace = _free_close('sdh', client, 2)
    names = list(hand.joint_names)
    k, f2 = names.index('knuckle_joint'), names.index('f2_rot_joint')
    for q, _ in trace:
        assert q[k] == pytest.approx(q[f2], abs=1e-3)
        assert q[k] == pytest.approx(np.pi / 3, abs=1e-3)
    # fully closed at rotation pi/3 the fingers meet at the palm centre and stall on each other
    # (self-collision); at rotation 0 the thumb passes between the two fingers: every joint closes
    # on its own to its limit
    pb.removeBody(hb.body, physicsClientId=client)
    hand, hb, q0, trace = _free_close('sdh', client, 0)
    q_end = trace[-1][0]
    for joint in ('f1_prox_joint', 'f1_dist_joint', 'thumb_prox_joint', 'thumb_dist_joint'):
        assert q_end[names.index(joint)] == pytest.approx(np.pi / 2, abs=0.03)


def test_unknown_rule_is_rejected():
    hand = load_hand('parallel_jaw')
    bad = dict(hand.description, closing={'rule': 'magic'})
    from graspq_core.hands.model import HandModel
    broken = HandModel(hand.name, hand.urdf_path, bad, hand.root_link, hand.urdf_joints)
    with pytest.raises(InputError, match='unknown closing rule'):
        build_motors(broken)


@pytest.mark.parametrize('name', ['barrett', 'sdh', 'parallel_jaw'])
def test_free_closing_reaches_every_limit(name, client):
    # no false stalls: in free space no joint may fall lag_tol behind its target
    hand = load_hand(name)
    hb = HandBody(hand, client)
    q0 = hb.reset(hand.preshapes[0])
    trace = []
    close_hand(hb, q0, ClosureSettings(), trace=trace)
    cols = [hand.joint_names.index(n) for n in hand.closing_joints]
    assert np.allclose(trace[-1][0][cols], hb.upper[cols], atol=0.03)


class _LateHand:
    """A hand body whose positions arrive ``delay`` steps late, as behind a loaded controller."""

    def __init__(self, hb, delay, window=None):
        self._hb, self._late = hb, []
        self._delay = delay
        for name in ('names', 'motors', 'hold_torque', 'speed', 'upper', 'lower', 'lag_tol'):
            setattr(self, name, getattr(hb, name))
        if window is not None:
            from graspq_core.closure.drive import Headway
            self.moving = Headway(window)

    def command(self, targets, forces):
        self._hb.command(targets, forces)

    def step(self):
        self._hb.step()
        self._late.append(self._hb.positions())

    def positions(self):
        return self._late[max(len(self._late) - 1 - self._delay, 0)]


@pytest.mark.parametrize('window', [None, 12])
def test_a_hand_that_reports_late_is_judged_blocked_only_without_a_headway_check(client, window):
    hand = load_hand('barrett')
    hb = HandBody(hand, client)
    q0 = hb.reset(hand.preshapes[0])
    late = _LateHand(hb, delay=6, window=window)
    close_hand(late, q0, ClosureSettings())
    med = [hand.joint_names.index(f'{f}_med_joint') for f in ('f1', 'f2', 'f3')]
    if window is None:
        # six steps late: the proximal joints look blocked in free space
        assert np.all(hb.positions()[med] < 1.0)
    else:
        assert np.allclose(hb.positions()[med], hb.upper[med], atol=0.03)


def test_the_headway_check_still_finds_a_blocked_joint():
    from graspq_core.closure.drive import Headway
    moving = Headway(window=5)
    advance = np.array([0.02, 0.02])
    q = np.zeros(2)
    seen = []
    for k in range(20):
        q = q + np.array([0.02, 0.0 if k >= 8 else 0.02])   # joint 1 stops after 8 steps
        seen.append(moving(q, advance))
    assert all(s[0] for s in seen)                 # a joint that keeps up always moves
    assert seen[8][1] and not seen[12][1]          # a blocked one is not, within a window
    # a new stage (another advance) starts a new window: too early to tell
    assert moving(q, np.array([0.02, 0.01]))[1]
