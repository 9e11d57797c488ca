"""Pre-grasp shapes sized to an object (graspq_core.candidates.pregrasp)."""

import numpy as np
import pytest

from graspq_core.candidates.pregrasp import pregrasp_family
from graspq_core.hands import load_hand


@pytest.mark.parametrize('hand', ['barrett', 'sdh'])
def test_the_opening_narrows_as_the_fingers_flex(hand):
    family = pregrasp_family(load_hand(hand))
    assert family.sized and {'opposed', 'circle', 'T'} <= set(family.spreads)
    for name in family.spreads:
        _, apertures = family._tables[name]
        assert (np.diff(apertures) < 0).all(), name
        assert apertures[0] > 0.2 and apertures[-1] < 0.1


@pytest.mark.parametrize('hand', ['barrett', 'sdh'])
@pytest.mark.parametrize('width', [0.04, 0.07, 0.10])
def test_a_shape_opens_the_object_width_plus_its_clearance(hand, width):
    model = load_hand(hand)
    family = pregrasp_family(model)
    shape = family.sized_shape('opposed', width, 0.015)
    assert shape.aperture == pytest.approx(width + 0.03, abs=0.004)
    for joint, value in shape.joints.items():
        low, high = model.limits[joint]
        assert low <= value <= high
    # a wider clearance flexes the fingers less
    assert family.sized_shape('opposed', width, 0.035).flexion < shape.flexion


def test_the_barrett_shapes_follow_its_breakaway_coupling():
    shape = pregrasp_family(load_hand('barrett')).sized_shape('circle', 0.06, 0.02)
    assert shape.joints['f1_dist_joint'] == pytest.approx(shape.joints['f1_med_joint'] / 3,
                                                          abs=1e-6)
    assert shape.joints['f1_spread'] == pytest.approx(np.pi / 3, abs=1e-5)


def test_a_hand_without_a_pregrasp_section_has_its_preshapes():
    hand = load_hand('parallel_jaw')
    family = pregrasp_family(hand)
    assert not family.sized and len(family.fixed) == len(hand.preshapes)
