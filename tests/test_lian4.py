"""lian4: circular invariance, the paper's construction, corner cutting, the adaptive rule, κ."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import circlecut
from support import (
    CONSTRUCTION,
    TANGENCY,
    cross,
    lian4_weights_paper,
    literal_construction,
    regular,
    tangency,
    tangent_polygon,
    triangle_incircle,
    turn_sines,
)


def worst_tangency(points, centre, r, levels=12, **kw):
    scheme, worst = circlecut.scheme("lian4"), 0.0
    for _ in range(levels):
        points = scheme.step(points, **kw)
        worst = max(worst, tangency(points, centre, r, kw.get("closed", True)))
    return worst


@pytest.mark.parametrize("n", range(3, 13))
def test_regular_polygons_stay_tangent_to_the_incircle(n):
    centre = (0.3, -1.7)
    assert worst_tangency(regular(n, 2.0, 0.4, centre=centre), centre, 2.0 * math.cos(math.pi / n)) <= TANGENCY


@pytest.mark.parametrize("n,m", [(5, 2), (7, 2), (7, 3), (8, 3), (9, 2), (9, 4), (12, 5)])
def test_regular_star_polygons_stay_tangent_to_the_incircle(n, m):
    assert worst_tangency(regular(n, 1.0, 0.1, step=m), (0, 0), math.cos(math.pi * m / n)) <= TANGENCY


coordinate = st.floats(-10, 10, allow_nan=False)


@settings(max_examples=40, deadline=None)
@given(st.lists(coordinate, min_size=6, max_size=6))
def test_random_triangles_stay_tangent_to_the_incircle(c):
    t = np.array(c).reshape(3, 2)
    sides = [np.linalg.norm(t[i] - t[i - 1]) for i in range(3)]
    area = abs(cross(t[1] - t[0], t[2] - t[0])) / 2
    if area <= 0.05 * max(sides) ** 2:
        return  # too thin for its incircle to be well conditioned
    centre, r = triangle_incircle(t)
    assert worst_tangency(t, centre, r) <= TANGENCY


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(0.25, 2.6), min_size=4, max_size=9), st.floats(0.1, 5), coordinate, coordinate)
def test_random_tangential_polygons_stay_tangent(gaps, radius, cx, cy):
    gaps = np.array(gaps) * (2 * np.pi / sum(gaps))
    if gaps.max() > 2.8:
        return
    p = tangent_polygon(np.cumsum(gaps), (cx, cy), radius)
    assert worst_tangency(p, (cx, cy), radius) <= TANGENCY


@st.composite
def convex_quadruples(draw):
    """P_{k−1}, P_k, P_{k+1}, P_{k+2} with both turns in one direction, at angles away from 0 and π."""
    t1, t2 = draw(st.floats(0.1, math.pi - 0.1)), draw(st.floats(0.1, math.pi - 0.1))
    lengths = [draw(st.floats(0.2, 5)) for _ in range(3)]
    heading, sign = draw(st.floats(0, 2 * math.pi)), draw(st.sampled_from([1, -1]))
    start = np.array([draw(coordinate), draw(coordinate)])
    pts, direction = [start], heading
    for turn, length in zip([0, t1, t2], lengths):
        direction += sign * turn
        pts.append(pts[-1] + length * np.array([math.cos(direction), math.sin(direction)]))
    return np.array(pts)


@settings(max_examples=200, deadline=None)
@given(convex_quadruples())
def test_formula_matches_the_papers_literal_construction(quad):
    out = circlecut.subdivide(quad, "lian4", 1, closed=False, keep_ends=False)
    new1, new2 = literal_construction(*quad)
    size = np.abs(quad).max() + 1
    assert np.linalg.norm(out[2] - new1) <= CONSTRUCTION * size
    assert np.linalg.norm(out[3] - new2) <= CONSTRUCTION * size


def cut_ratios(p, out):
    """(ω₁, ω₂) per edge from one closed level, and the new points' distances from the edge line."""
    q = np.roll(p, -1, 0)
    e = q - p
    ee = np.einsum("ij,ij->i", e, e)
    w1 = np.einsum("ij,ij->i", out[0::2] - p, e) / ee
    w2 = np.einsum("ij,ij->i", q - out[1::2], e) / ee
    off = np.abs(cross(e, out[0::2] - p)) / np.sqrt(ee)
    return w1, w2, off


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(st.integers(-4, 4), st.integers(-4, 4)), min_size=3, max_size=10))
def test_adaptive_rule_cuts_with_chaikin_on_exactly_the_spec_edges(cells):
    # Small integer grids give plenty of collinear, repeated and non-convex vertices.
    p = np.array(cells, dtype=float)
    out = circlecut.subdivide(p, "lian4", 1)
    n = len(p)
    for k in range(n):
        prev, a, b, nxt = p[k - 1], p[k], p[(k + 1) % n], p[(k + 2) % n]
        expected = lian4_weights_paper(prev, a, b, nxt) if np.any(a != b) else None
        if expected is None:
            np.testing.assert_array_equal(out[2 * k], 0.75 * a + 0.25 * b)
            np.testing.assert_array_equal(out[2 * k + 1], 0.25 * a + 0.75 * b)
        else:
            w1, w2 = expected
            np.testing.assert_allclose(out[2 * k], (1 - w1) * a + w1 * b, rtol=0, atol=1e-12 * 8)
            np.testing.assert_allclose(out[2 * k + 1], w2 * a + (1 - w2) * b, rtol=0, atol=1e-12 * 8)


def test_named_degenerate_shapes_take_chaikin_on_the_edges_worked_out_by_hand():
    p = np.array([[0, 0], [2, 0], [4, 0], [6, 1], [7, 3], [7, 3], [6, 5], [3, 6], [3.5, 4], [1, 5], [-1, 3]])
    # Vertex 1 is collinear (edges 0, 1), vertices 4 and 5 repeat (edges 3, 4, 5), vertex 8 is reflex
    # (edges 7, 8); every other vertex turns left, so edges 2, 6, 9, 10 are locally convex.
    fallback = {0, 1, 3, 4, 5, 7, 8}
    out = circlecut.subdivide(p, "lian4", 1)
    for k in range(len(p)):
        a, b = p[k], p[(k + 1) % len(p)]
        is_chaikin = np.array_equal(out[2 * k], 0.75 * a + 0.25 * b) and np.array_equal(
            out[2 * k + 1], 0.25 * a + 0.75 * b
        )
        assert is_chaikin == (k in fallback), k


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(coordinate, coordinate), min_size=3, max_size=12))
def test_new_points_cut_each_edge_within_its_bounds(cells):
    p = np.array(cells)
    if np.any(np.linalg.norm(np.roll(p, -1, 0) - p, axis=1) < 1e-6):
        return
    w1, w2, off = cut_ratios(p, circlecut.subdivide(p, "lian4", 1))
    # Bounds hold to the rounding of a coordinate, measured in units of each edge.
    scale = np.abs(p).max() + 1
    slack = 4e-16 * scale / np.linalg.norm(np.roll(p, -1, 0) - p, axis=1)
    assert np.all(w1 >= -slack) and np.all(w2 >= -slack) and np.all(w1 + w2 <= 1 + 2 * slack)
    assert np.all(off <= 1e-15 * scale)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(0.2, 2.0), min_size=3, max_size=10), st.floats(0.5, 3))
def test_convex_input_stays_convex(gaps, stretch):
    gaps = np.array(gaps) * (2 * np.pi / sum(gaps))
    if gaps.max() > 2.6:
        return
    p = tangent_polygon(np.cumsum(gaps)) * [stretch, 1.0]  # an affine image: convex, no incircle
    out = circlecut.subdivide(p, "lian4", 6)
    assert np.all(turn_sines(out) > 0)


def test_kappa_one_is_the_default():
    p = tangent_polygon([0.0, 1.1, 2.5, 3.6, 5.0])
    np.testing.assert_array_equal(circlecut.subdivide(p, "lian4", 5, kappa=1.0), circlecut.subdivide(p, "lian4", 5))


def support_function(points, directions):
    return (points @ np.column_stack([np.cos(directions), np.sin(directions)]).T).max(axis=0)


def test_kappa_curves_on_the_square_are_nested_and_touch_the_edge_midpoints():
    square = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float)
    directions = np.linspace(0, 2 * np.pi, 721)
    supports = []
    for kappa in (0.5, 0.9, 1.0, 1.1):
        curve = circlecut.subdivide(square, "lian4", 5, kappa=kappa)
        assert np.all(turn_sines(curve) > 0)
        for midpoint in ([1, 0], [0, 1], [-1, 0], [0, -1]):
            assert tangency(curve, midpoint, 1.0) >= 0  # well defined
            seg = np.roll(curve, -1, 0) - curve
            t = np.clip(np.einsum("ij,ij->i", midpoint - curve, seg) / np.einsum("ij,ij->i", seg, seg), 0, 1)
            assert np.min(np.linalg.norm(curve + t[:, None] * seg - midpoint, axis=1)) <= 1e-14
        supports.append(support_function(curve, directions))
    for inner, outer in zip(supports, supports[1:]):
        assert np.all(inner <= outer + 1e-15)
        assert np.any(inner < outer - 1e-3)  # nested, not equal: the diagonals separate them


@pytest.mark.parametrize("kappa", [0.0, -1.0, -1e-300, float("nan"), float("inf")])
def test_kappa_out_of_range_is_an_error(kappa):
    with pytest.raises(circlecut.InputError, match="kappa"):
        circlecut.subdivide(regular(4), "lian4", 1, kappa=kappa)


def test_open_arcs_of_regular_polygons_stay_tangent():
    arc = regular(12, 1.0)[:6]
    r = math.cos(math.pi / 12)
    free = worst_tangency(arc, (0, 0), r, levels=10, closed=False, keep_ends=False)
    assert free <= TANGENCY
    kept = worst_tangency(arc, (0, 0), r, levels=10, closed=False, keep_ends=True)
    assert kept <= 1e-4  # the straight stubs at the kept ends meet the arc only approximately (docs/schemes.md §7)
