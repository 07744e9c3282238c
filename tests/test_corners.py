"""Sharp corners: kept exactly, straight runs between them stay straight, the rest is smoothed."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import circlecut
from circlecut.corners import corner_indices, turning_degrees

SCHEMES = [info["name"] for info in circlecut.schemes()]
# An L-shape on the axes: three collinear vertices on each leg and the corner at (3, 0).
L_SHAPE = np.array([[0, 0], [1, 0], [2, 0], [3, 0], [3, 1], [3, 2], [3, 3]], dtype=float)


def test_turning_angles_of_known_polygons():
    hexagon = np.array([[math.cos(t), math.sin(t)] for t in np.arange(6) * math.pi / 3])
    assert np.allclose(turning_degrees(hexagon, True), 60)
    assert np.allclose(turning_degrees(L_SHAPE, False), [0, 0, 0, 90, 0, 0, 0])
    # Repeated points do not hide a corner: the turn is taken between distinct neighbours.
    repeated = np.array([[0, 0], [1, 0], [1, 0], [1, 1]], dtype=float)
    assert turning_degrees(repeated, False)[1:3].max() == pytest.approx(90)
    hairpin = np.array([[0, 0], [1, 0], [0, 0]], dtype=float)
    assert turning_degrees(hairpin, False)[1] == pytest.approx(180)


@pytest.mark.parametrize("name", SCHEMES)
def test_an_l_shape_keeps_its_corner_and_its_legs_stay_straight(name):
    out = circlecut.subdivide(L_SHAPE, name, 4, closed=False, keep_corners=45)
    assert [3.0, 0.0] in out.tolist()  # the corner, exactly
    on_a_leg = (out[:, 1] == 0) | (out[:, 0] == 3)
    assert on_a_leg.all(), out[~on_a_leg][:3]
    # Without the corner the same scheme rounds it off (interpolating schemes keep the vertex itself).
    rounded = circlecut.subdivide(L_SHAPE, name, 4, closed=False)
    assert not ((rounded[:, 1] == 0) | (rounded[:, 0] == 3)).all()


@pytest.mark.parametrize("name", SCHEMES)
def test_a_collinear_run_between_corners_stays_on_its_line(name):
    # A triangle whose slanted side carries five collinear vertices.
    a, b = np.array([4.0, 0.0]), np.array([0.0, 3.0])
    side = [a + t * (b - a) for t in (0, 0.2, 0.45, 0.5, 0.8)]
    polygon = np.array([[0.0, 0.0], *side, b])
    out = circlecut.subdivide(polygon, name, 4, keep_corners=30)
    normal = np.array([3.0, 4.0]) / 5
    on_slant = np.abs((out - a) @ normal) < 1e-14 * 5
    on_axes = (out[:, 0] == 0) | (out[:, 1] == 0)
    assert (on_slant | on_axes).all()
    for corner in ([0.0, 0.0], [4.0, 0.0], [0.0, 3.0]):
        assert corner in out.tolist()


def test_pieces_are_smoothed_as_open_curves_on_their_own():
    out = circlecut.subdivide(L_SHAPE, "lian4", 3, closed=False, corners=[3])
    first = circlecut.subdivide(L_SHAPE[:4], "lian4", 3, closed=False)
    second = circlecut.subdivide(L_SHAPE[3:], "lian4", 3, closed=False)
    assert np.array_equal(out, np.vstack([first, second[1:]]))


def test_a_closed_curve_with_corners_starts_at_its_first_corner_and_closes_on_itself():
    square = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], dtype=float)
    out = circlecut.subdivide(square, "lian4", 2, corners=[1, 3])
    assert out[0].tolist() == [2.0, 0.0] and [0.0, 2.0] in out.tolist()
    assert not np.array_equal(out[0], out[-1])
    half = circlecut.subdivide([[2, 0], [2, 2], [0, 2]], "lian4", 2, closed=False)
    assert np.array_equal(out[: len(half)], half)


def test_corners_that_no_vertex_reaches_change_nothing():
    pentagon = np.array([[math.cos(t), math.sin(t)] for t in np.arange(5) * 2 * math.pi / 5])
    assert np.array_equal(
        circlecut.subdivide(pentagon, "lian4", 4, keep_corners=80), circlecut.subdivide(pentagon, "lian4", 4)
    )


def test_a_corner_on_repeated_points_is_kept_without_zero_length_pieces():
    curve = np.array([[0, 0], [1, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    for closed in (True, False):
        out = circlecut.subdivide(curve, "lian4", 3, closed=closed, keep_corners=60)
        assert np.isfinite(out).all() and [1.0, 0.0] in out.tolist()
    assert corner_indices(curve, True, keep_corners=60).tolist() == [0, 1, 2, 3, 4]


def test_the_batch_cuts_every_curve_as_the_single_call_does():
    curves = [L_SHAPE, L_SHAPE[::-1] * 2, np.array([[0, 0], [4, 0], [1, 3]], dtype=float)]
    flags = np.array([False, False, True])
    coords, offsets = circlecut.subdivide_many(curves, None, "lian4", 3, closed=flags, keep_corners=75)
    for i, curve in enumerate(curves):
        single = circlecut.subdivide(curve, "lian4", 3, closed=bool(flags[i]), keep_corners=75)
        assert np.array_equal(coords[offsets[i] : offsets[i + 1]], single)


def test_corners_with_levels_chosen_by_accuracy():
    out = circlecut.subdivide(L_SHAPE, "lian4", closed=False, corners=[3], max_segment=0.05)
    assert [3.0, 0.0] in out.tolist()
    assert np.hypot(*np.diff(out, axis=0).T).max() <= 0.05


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"corners": [9]}, "entry 0 is 9"),
        ({"corners": [1.5]}, "vertex indices"),
        ({"keep_corners": 0}, "(0, 180]"),
        ({"keep_corners": 200}, "(0, 180]"),
        ({"keep_corners": True}, "(0, 180]"),
        ({"keep_corners": 30, "keep_ends": False}, "keep_ends=False"),
    ],
)
def test_bad_corner_arguments_are_named(kwargs, message):
    with pytest.raises(circlecut.InputError, match=message.replace("(", r"\(").replace("]", r"\]").replace("[", r"\[")):
        circlecut.subdivide(L_SHAPE, "lian4", 2, closed=False, **kwargs)


def test_a_bad_curve_in_a_batch_with_corners_is_named_by_index():
    with pytest.raises(circlecut.InputError, match="curve 1: point 1"):
        circlecut.subdivide_many([L_SHAPE, [[0, 0], [1, float("nan")], [2, 2]]], None, "lian4", 2, keep_corners=30)


@given(
    st.lists(st.tuples(st.integers(-20, 20), st.integers(-20, 20)), min_size=3, max_size=12),
    st.floats(10, 170),
    st.booleans(),
)
def test_every_corner_found_is_in_the_output(raw, degrees, closed):
    points = np.array(raw, dtype=float)
    out = circlecut.subdivide(points, "chaikin", 3, closed=closed, keep_corners=degrees)
    assert np.isfinite(out).all()
    found = corner_indices(points, closed, keep_corners=degrees)
    kept = {tuple(p) for p in out.tolist()}
    assert all(tuple(points[i]) in kept for i in found)
