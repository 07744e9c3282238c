"""Open polygons (docs/schemes.md §7): kept ends, phantom vertices, sizes, two points."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import circlecut
from support import ARITY, PAIR_DEGREE, PAIR_START, SCHEMES, VERTEX_SLOTS

polylines = st.lists(st.tuples(st.floats(-20, 20), st.floats(-20, 20)), min_size=2, max_size=9).map(np.array)


def open_size(name, n, keep_ends):
    if name in PAIR_DEGREE:  # 2N − m pairs from N, and the two kept ends
        return 2 * PAIR_START[name](n, keep_ends) - PAIR_DEGREE[name] + (2 if keep_ends else 0)
    a, v = ARITY.get(name, 2), VERTEX_SLOTS.get(name, 0)
    return v * n + (a - v) * (n - 1) + (2 if keep_ends and v == 0 else 0)


@pytest.mark.parametrize("name", SCHEMES)
@settings(max_examples=25, deadline=None)
@given(p=polylines)
def test_open_curves_keep_their_ends_and_have_the_spec_size(name, p):
    for keep_ends in (True, False):
        n, out = len(p), p
        if n < circlecut.scheme(name).min_points(closed=False, keep_ends=keep_ends):
            with pytest.raises(circlecut.errors.TooFewPointsError, match=r"an open polygon needs at least \d+ points"):
                circlecut.subdivide(out, name, 1, closed=False, keep_ends=keep_ends)
            continue
        for _ in range(3):
            expected = open_size(name, n, keep_ends)
            out = circlecut.subdivide(out, name, 1, closed=False, keep_ends=keep_ends)
            assert len(out) == expected and np.isfinite(out).all()
            n = expected
        if keep_ends:
            assert np.array_equal(out[0], p[0]) and np.array_equal(out[-1], p[-1])


@pytest.mark.parametrize("name", SCHEMES)
def test_two_points_make_a_straight_segment(name):
    p = np.array([[1.0, 2.0], [4.0, 6.0]])
    out = circlecut.subdivide(p, name, 4, closed=False)
    assert np.array_equal(out[0], p[0]) and np.array_equal(out[-1], p[-1])
    d = p[1] - p[0]
    t = (out - p[0]) @ d / (d @ d)
    assert np.allclose(p[0] + t[:, None] * d, out, atol=1e-13, rtol=0)  # on the line
    assert np.all(np.diff(t) >= -1e-15)  # in order


def test_corner_cutting_without_kept_ends_drops_the_end_points():
    p = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0]])
    out = circlecut.subdivide(p, "chaikin", 1, closed=False, keep_ends=False)
    np.testing.assert_array_equal(out, [[1, 0], [3, 0], [4, 1], [4, 3]])
    kept = circlecut.subdivide(p, "chaikin", 1, closed=False)
    np.testing.assert_array_equal(kept, [[0, 0], [1, 0], [3, 0], [4, 1], [4, 3], [4, 4]])


def test_bspline_vertex_rule_reaches_the_ends_through_the_straight_phantom():
    p = np.array([[0.0, 0.0], [4.0, 1.0], [5.0, 4.0], [2.0, 6.0]])
    for name in ("quintic", "quartic3"):
        free = circlecut.subdivide(p, name, 1, closed=False, keep_ends=False)
        np.testing.assert_allclose(free[[0, -1]], p[[0, -1]], atol=1e-15, rtol=0)


def test_mirror_phantom_gives_the_end_edge_the_turn_of_its_neighbour():
    # A quarter of a regular octagon: with the mirror phantom, lian4 cuts the end edges like the others.
    t = np.pi / 4 * np.arange(3)
    arc = np.column_stack([np.cos(t), np.sin(t)])
    out = circlecut.subdivide(arc, "lian4", 1, closed=False, keep_ends=False)
    closed = circlecut.subdivide(
        np.column_stack([np.cos(np.pi / 4 * np.arange(8)), np.sin(np.pi / 4 * np.arange(8))]), "lian4", 1
    )
    np.testing.assert_allclose(out, closed[:4], atol=1e-15, rtol=0)
