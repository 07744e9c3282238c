"""circlecut.analysis on curves whose answers are known."""

import math
import subprocess
import sys

import numpy as np
import pytest

import circlecut
from circlecut import analysis as A
from circlecut.paper.shapes import QUADRILATERAL, SCALENE_TRIANGLE, SQUARE, TANGENTIAL_PENTAGON
from support import regular


def arc(radius=2.0, centre=(1.0, -3.0), n=200, span=2 * math.pi, uneven=False):
    t = np.linspace(0, span, n, endpoint=span < 2 * math.pi)
    if uneven:
        t = t + 0.3 * np.sin(3 * t) / n
    return np.asarray(centre) + radius * np.column_stack([np.cos(t), np.sin(t)])


def test_curvature_of_a_sampled_circle_is_one_over_its_radius():
    for uneven in (False, True):
        k = A.curvature(arc(uneven=uneven))
        np.testing.assert_allclose(k, 0.5, rtol=1e-12)
    np.testing.assert_allclose(A.curvature(arc()[::-1]), -0.5, rtol=1e-12)  # clockwise: negative
    assert len(A.curvature(arc(span=1.0), closed=False)) == 198


def test_curvature_of_a_straight_line_and_repeated_points_is_zero():
    line = np.column_stack([np.arange(5.0), 2 * np.arange(5.0)])
    assert np.all(A.curvature(line, closed=False) == 0)
    assert np.all(A.curvature([[0, 0], [0, 0], [1, 0]], closed=False) == 0)


def test_fit_circle_recovers_centre_and_radius_even_from_an_arc():
    centre, r = A.fit_circle(arc(3.0, (5.0, 7.0), 40, span=1.2))
    np.testing.assert_allclose(centre, [5, 7], atol=1e-10)
    assert abs(r - 3.0) < 1e-10
    noisy = arc(1.0, (0, 0), 500) + np.random.default_rng(0).normal(0, 1e-3, (500, 2))
    c, r = A.fit_circle(noisy)
    assert np.linalg.norm(c) < 1e-3 and abs(r - 1) < 1e-3


def test_radial_deviation_and_tangency_error():
    assert A.radial_deviation(arc(), (1.0, -3.0), 2.0) < 1e-15
    assert abs(A.radial_deviation(SQUARE, (0, 0), 1.0) - (math.sqrt(2) - 1)) < 1e-15
    assert A.tangency_error(SQUARE, (0, 0), 1.0) < 1e-15
    assert abs(A.tangency_error(SQUARE, (0, 0), 0.5) - 1.0) < 1e-15
    assert A.tangency_error(SQUARE[:3], (0, 0), 1.0, closed=False) < 1e-15


def test_incircle_finds_it_or_says_none():
    centre, r = A.incircle(TANGENTIAL_PENTAGON)
    assert np.linalg.norm(centre) < 1e-12 and abs(r - 1) < 1e-12
    centre, r = A.incircle(SCALENE_TRIANGLE)
    assert A.tangency_error(SCALENE_TRIANGLE, centre, r) < 1e-14
    assert A.incircle(QUADRILATERAL) is None  # convex, but no circle touches all four sides
    assert A.incircle([[0, 0], [4, 0], [4, 3], [2, 1], [0, 3]]) is None  # not convex
    assert abs(A.incircle(regular(5, 1.0, step=2))[1] - math.cos(2 * math.pi / 5)) < 1e-12  # star {5/2}


def test_curvature_comb_points_outward_by_scale_times_curvature():
    bases, tips = A.curvature_comb(arc(2.0, (0, 0)), scale=3.0)
    np.testing.assert_allclose(np.linalg.norm(tips, axis=1), 2.0 + 1.5, rtol=1e-9)
    np.testing.assert_array_equal(bases, arc(2.0, (0, 0)))


def test_turning_angles_and_arc_length():
    np.testing.assert_allclose(A.turning_angles(SQUARE), math.pi / 2)
    np.testing.assert_allclose(A.arc_length(SQUARE), [0, 2, 4, 6])


@pytest.mark.parametrize("name,expected", [("chaikin", 2.0), ("quintic", 5.0), ("quartic3", 4.0)])
@pytest.mark.parametrize(
    "polygon", [QUADRILATERAL, SCALENE_TRIANGLE, np.array([[0, 0], [3, 1], [4, 4], [1, 5], [-1, 2]])]
)
def test_smoothness_of_the_bspline_schemes_matches_their_bsplines(name, expected, polygon):
    figures = A.smoothness(name, polygon, 6 if name == "quartic3" else 8)
    assert abs(figures.exponent - expected) <= 0.15
    assert figures.curvature_bounded
    assert abs(figures.angle_decay - 1 / figures.arity) < 0.05
    assert figures.rates[1][-1] == pytest.approx(1.0, abs=0.05)


def test_smoothness_sees_the_dlg_curvature_blow_up():
    figures = A.smoothness("dlg4", QUADRILATERAL, 8)
    assert not figures.curvature_bounded and figures.curvature_max[-1] > figures.curvature_max[-3]
    assert len(figures.levels) == 9 and np.isnan(figures.rates[2][0])


def test_compare_is_a_table_of_columns():
    table = A.compare(["lian4", "chaikin", circlecut.scheme("lian4", kappa=0.9)], TANGENTIAL_PENTAGON, 5)
    assert {len(column) for column in table.values()} == {3}
    assert table["scheme"] == ["lian4", "chaikin", "lian4"]
    assert table["circle"][0] == "incircle tangency" and table["circle_error"][0] < 1e-13
    assert table["circle"][1] == "best-fit radial" and table["circle_error"][1] > 1e-3
    assert table["points"] == [5 * 32] * 3


@pytest.mark.parametrize(
    "call",
    [
        lambda: A.curvature([[0, 0], [1, float("nan")], [2, 0]]),
        lambda: A.fit_circle([[0, 0], [1, 1]]),
        lambda: A.fit_circle(np.zeros((0, 2))),
        lambda: A.tangency_error([[0, 0, 0]], (0, 0), 1),
        lambda: A.incircle("square"),
        lambda: A.smoothness("lian4", SQUARE, 1),
        lambda: A.smoothness("nope", SQUARE, 3),
    ],
)
def test_bad_input_is_an_input_error(call):
    with pytest.raises(circlecut.InputError):
        call()


def test_nan_is_named_with_its_index():
    with pytest.raises(circlecut.InputError, match="point 1 has a non-finite coordinate"):
        A.radial_deviation([[0, 0], [float("inf"), 0], [1, 1]], (0, 0), 1)


def test_importing_circlecut_does_not_need_matplotlib():
    code = "import sys, circlecut, circlecut.analysis, circlecut.cli; print('matplotlib' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True).stdout.strip() == "False"
