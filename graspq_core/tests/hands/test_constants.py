"""Per-hand constants: area_max from the opened hand, volume_max by Monte Carlo, YAML update."""

import shutil

import numpy as np
import pytest

from graspq_core.hands import HANDS_DIR, load_hand
from graspq_core.hands.constants import area_max, polygon_area, volume_max, write_constants


def test_polygon_area_of_a_unit_square_and_degenerate_sets():
    assert polygon_area(np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]])) == pytest.approx(1)
    assert polygon_area(np.array([[0, 0], [1, 1]])) == 0.0
    assert polygon_area(np.array([[0, 0], [1, 1], [2, 2]])) == 0.0


def test_parallel_jaw_area_is_its_open_pad_rectangle():
    # tips 0.085 m apart, pad corners 0.022 m wide
    assert area_max(load_hand('parallel_jaw')) == pytest.approx(0.085 * 0.022, rel=1e-4)


def test_barrett_open_area_is_the_largest_over_the_spreads():
    hand = load_hand('barrett')
    area = area_max(hand)
    # three tips on a circle of radius < 0.2 m: below the equilateral triangle of that circle
    assert 0.01 < area < 3 * np.sqrt(3) / 4 * 0.2 ** 2
    assert hand.area_max == pytest.approx(area, rel=1e-3)  # the stored value is up to date


def test_volume_max_monte_carlo_and_write(tmp_path):
    folder = tmp_path / 'jaw'
    shutil.copytree(HANDS_DIR / 'parallel_jaw', folder)
    hand = load_hand(str(folder))
    value, stats = volume_max(hand, n_objects=2, per_object=4, seed=1)
    assert stats['closures'] == 8
    assert np.isnan(value) or value > 0
    write_constants(hand, {'area_max': 0.5, 'volume_max': 0.25})
    text = (folder / 'hand.yaml').read_text()
    assert 'area_max: 0.5' in text and 'volume_max: 0.25' in text
    assert '# recompute with' in text  # comments kept
