"""subdivide(..., out=array): the result written into the caller's buffer, the numpy way."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import circlecut
from support import SCHEMES

SQUARE = [[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]]
polygons = st.lists(st.tuples(st.floats(-50, 50), st.floats(-50, 50)), min_size=4, max_size=9)


@pytest.mark.parametrize("name", SCHEMES)
@settings(max_examples=10, deadline=None)
@given(points=polygons, closed=st.booleans(), keep_ends=st.booleans(), levels=st.integers(0, 3))
def test_out_holds_what_a_new_array_would(name, points, closed, keep_ends, levels):
    chosen = circlecut.scheme(name)
    if len(points) < chosen.min_points(closed=closed, keep_ends=keep_ends):
        return
    expected = chosen.subdivide(points, levels, closed, keep_ends=keep_ends)
    rows = chosen.level_sizes(len(points), levels, closed=closed, keep_ends=keep_ends)[-1]
    buffer = np.full((rows, 2), np.nan)
    got = circlecut.subdivide(points, chosen, levels, closed, keep_ends=keep_ends, out=buffer)
    assert got is buffer
    np.testing.assert_array_equal(buffer, expected)


def test_the_other_routes_copy_into_out():
    # Corners, levels by tolerance and a Python rule are made apart, then written into out.
    midpoints = circlecut.NonlinearScheme("mid", 2, lambda a, p, q, b: np.stack([p, (p + q) / 2], 1), vertex_slots=1)
    for scheme, settings_ in [("chaikin", {"keep_corners": 30}), ("lian4", {"tolerance": 1e-3}), (midpoints, {})]:
        expected = circlecut.subdivide(SQUARE, scheme, **settings_)
        buffer = np.zeros_like(expected)
        assert circlecut.subdivide(SQUARE, scheme, out=buffer, **settings_) is buffer
        np.testing.assert_array_equal(buffer, expected)
        with pytest.raises(circlecut.BufferLengthError, match=f"holds 3 points, the result has {len(expected)}"):
            circlecut.subdivide(SQUARE, scheme, out=np.zeros((3, 2)), **settings_)


def test_a_buffer_it_cannot_use_is_refused_and_left_alone():
    square = np.array(SQUARE)
    read_only = np.zeros((32, 2))
    read_only.flags.writeable = False
    cases = [
        (np.zeros((31, 2)), circlecut.BufferLengthError, "holds 31 points, the result has 32"),
        (np.zeros((32, 3)), circlecut.InputError, r"shape \(n, 2\)"),
        (np.zeros((32, 2), dtype=np.float32), circlecut.InputError, "float64"),
        (np.zeros((64, 2))[::2], circlecut.InputError, "C-contiguous"),
        (read_only, circlecut.InputError, "writeable"),
        ([[0.0, 0.0]] * 32, circlecut.InputError, "got list"),
    ]
    for buffer, error, message in cases:
        before = np.array(buffer, copy=True)
        with pytest.raises(error, match=message):
            circlecut.subdivide(square, "lian4", 3, out=buffer)
        np.testing.assert_array_equal(np.asarray(buffer), before)
    with pytest.raises(circlecut.InputError, match="other than the input"):
        circlecut.subdivide(square, "lian4", 0, out=square)
    np.testing.assert_array_equal(square, SQUARE)
    with pytest.raises(circlecut.InputError, match="ArcSpline"):
        circlecut.subdivide(square, "lian4", tolerance=1e-3, arcs=True, out=np.zeros((4, 2)))


def test_out_is_not_taken_for_a_scheme_parameter():
    buffer = np.zeros((32, 2))
    circlecut.subdivide(SQUARE, "lian4", 3, kappa=0.9, out=buffer)
    np.testing.assert_array_equal(buffer, circlecut.subdivide(SQUARE, "lian4", 3, kappa=0.9))
