import numpy as np
import pytest

from graspq_core.metrics.contact_polygon import (centroid_metric, convex_polygon, interior_angles,
                                                 plane_coordinates, polygon_area, polygon_metrics,
                                                 shape_metric, triangle_metrics)


def test_qb1_is_one_when_centred_and_falls_with_the_offset(equilateral):
    points, _ = equilateral(radius=0.05)
    assert centroid_metric(points, np.zeros(3), 0.1) == pytest.approx(1.0)
    assert centroid_metric(points, np.array([0.03, 0.04, 0.0]), 0.1) == pytest.approx(0.5)


def test_qb1_goes_negative_beyond_distance_max():
    points = np.array([[2.0, 0.0, 0.0]])
    assert centroid_metric(points, np.zeros(3), 1.0) == pytest.approx(-1.0)


def test_equilateral_triangle_is_regular(equilateral):
    points, _ = equilateral(radius=1.0)
    area, qb3 = triangle_metrics(points)
    assert qb3 == pytest.approx(1.0)
    assert area == pytest.approx(3 * np.sqrt(3) / 4)
    assert polygon_metrics(points) == pytest.approx((3 * np.sqrt(3) / 4, 1.0))


def test_right_isosceles_triangle_by_hand():
    # angles 90, 45, 45; mean 60; deviations 30 + 15 + 15 = 60; theta_max = 240 -> 0.75
    points = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    area, qb3 = triangle_metrics(points)
    assert area == pytest.approx(0.5)
    assert qb3 == pytest.approx(0.75)


@pytest.mark.parametrize('n', [3, 4, 5])
def test_collinear_contacts_have_no_polygon(n):
    points = np.outer(np.linspace(-1, 1, n), [1.0, 2.0, 3.0])
    assert polygon_metrics(points) == (0.0, 0.0)
    if n == 3:
        area, qb3 = triangle_metrics(points)
        assert area == 0.0 and qb3 == 0.0


def test_coincident_contacts_have_no_polygon():
    points = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    area, qb3 = triangle_metrics(points)
    assert area == 0.0 and qb3 == 0.0
    assert polygon_metrics(np.vstack([points, points[:1]])) == (0.0, 0.0)


def test_square_is_regular_and_inner_points_do_not_count():
    square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    assert polygon_metrics(square) == pytest.approx((1.0, 1.0))
    with_inner = np.vstack([square, [[0.5, 0.5, 0.0], [0.5, 0.0, 0.0]]])   # centre, on an edge
    assert polygon_metrics(with_inner) == pytest.approx((1.0, 1.0))


def test_points_are_projected_onto_their_least_squares_plane():
    # A unit square with two opposite corners lifted by +h and two by -h: the LS plane is z = 0.
    h = 0.1
    points = np.array([[0, 0, h], [1, 0, -h], [1, 1, h], [0, 1, -h]], float)
    xy = plane_coordinates(points)
    assert polygon_area(convex_polygon(xy)) == pytest.approx(1.0)


def test_line_degenerate_polygon_scores_zero_and_regular_one():
    for k in (3, 4, 6):
        line = np.array([0.0, 0.0] + [180.0] * (k - 2))
        assert shape_metric(line) == pytest.approx(0.0)
        assert shape_metric(np.full(k, 180.0 * (k - 2) / k)) == pytest.approx(1.0)


def test_interior_angles_of_a_convex_polygon_sum_to_the_polygon_rule():
    rng = np.random.default_rng(0)
    corners = convex_polygon(rng.normal(size=(12, 2)))
    assert np.sum(interior_angles(corners)) == pytest.approx(180.0 * (len(corners) - 2))


def test_stacked_triangles_match_the_general_path():
    rng = np.random.default_rng(1)
    points = rng.normal(size=(20, 3, 3))
    area, qb3 = triangle_metrics(points)
    general = np.array([polygon_metrics(p) for p in points])
    assert np.allclose(area, general[:, 0]) and np.allclose(qb3, general[:, 1])
