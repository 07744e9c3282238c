"""subdivide_many: one call for many curves, the same as one call per curve; bad curves named."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import circlecut
from support import SCHEMES

curves = st.lists(
    st.lists(st.tuples(st.floats(-50, 50), st.floats(-50, 50)), min_size=3, max_size=9), min_size=1, max_size=12
)


@pytest.mark.parametrize("name", SCHEMES)
@settings(max_examples=15, deadline=None)
@given(parts=curves, flags=st.lists(st.booleans(), min_size=12, max_size=12), keep_ends=st.booleans())
def test_a_batch_equals_one_call_per_curve(name, parts, flags, keep_ends):
    closed = flags[: len(parts)]
    chosen = circlecut.scheme(name)
    short = [
        i for i, (p, c) in enumerate(zip(parts, closed)) if len(p) < chosen.min_points(closed=c, keep_ends=keep_ends)
    ]
    if short:  # an open polygon too short for a high-degree scheme: the batch names the first
        with pytest.raises(circlecut.errors.TooFewPointsError, match=rf"^curve {short[0]}: "):
            circlecut.subdivide_many(parts, None, name, 2, closed=closed, keep_ends=keep_ends)
        return
    out, offsets = circlecut.subdivide_many(parts, None, name, 2, closed=closed, keep_ends=keep_ends)
    assert offsets[0] == 0 and offsets[-1] == len(out) and len(offsets) == len(parts) + 1
    for i, (part, c) in enumerate(zip(parts, closed)):
        alone = circlecut.subdivide(part, name, 2, closed=c, keep_ends=keep_ends)
        np.testing.assert_array_equal(out[offsets[i] : offsets[i + 1]], alone)


def test_arrays_and_offsets_one_closed_flag_for_all_and_threads():
    rng = np.random.default_rng(3)
    coords = rng.uniform(-10, 10, (8 * 500, 2))
    offsets = np.arange(0, 8 * 500 + 1, 8)
    one, off1 = circlecut.subdivide_many(coords, offsets, "lian4", 3, threads=1)
    two, _ = circlecut.subdivide_many(coords, offsets, "lian4", 3, threads=2)
    np.testing.assert_array_equal(one, two)
    np.testing.assert_array_equal(off1, np.arange(0, 64 * 500 + 1, 64))
    np.testing.assert_array_equal(one[64 * 7 : 64 * 8], circlecut.subdivide(coords[56:64], "lian4", 3))


def test_levels_zero_copies_and_a_python_rule_runs_curve_by_curve():
    parts = [[[0, 0], [1, 0], [0, 1]], [[5, 5], [6, 5], [6, 6], [5, 6]]]
    out, offsets = circlecut.subdivide_many(parts, None, "chaikin", 0)
    np.testing.assert_array_equal(out, np.concatenate(parts)) and offsets.tolist() == [0, 3, 7]
    mine = circlecut.LinearScheme(2, [[(0, 0.75), (1, 0.25)], [(0, 0.25), (1, 0.75)]])
    rule = circlecut.NonlinearScheme(
        "chaikin_py", 2, lambda a, p, q, b: np.stack([0.75 * p + 0.25 * q, 0.25 * p + 0.75 * q], 1)
    )
    native, _ = circlecut.subdivide_many(parts, None, mine, 2)
    python, offsets = circlecut.subdivide_many(parts, None, rule, 2)
    np.testing.assert_allclose(python, native, atol=1e-15) and offsets.tolist() == [0, 12, 28]


@pytest.mark.parametrize(
    "coords,offsets,closed,message",
    [
        (np.zeros((6, 2)), [0, 3, 5], True, r"offsets\[2\]: the last offset must be 6"),
        (np.zeros((6, 2)), [1, 3, 6], True, r"offsets\[0\]: the first offset must be 0"),
        (np.zeros((6, 2)), [0, 4, 3, 6], True, r"offsets\[2\]: offsets must not decrease"),
        (np.zeros((6, 2)), [0, -3, 6], True, r"offsets\[1\]: -3 is negative"),
        (np.zeros((6, 2)), [0, 3, 6], [True, False, True], "closed has 3 entries for 2 curves"),
        (np.zeros((6, 2)), [0, 3, 6], "yes", "closed must be a bool"),
        (np.zeros((6, 2)), [0.0, 3.0, 6.0], True, "offsets must be a 1-d array of whole numbers"),
        (np.zeros((6, 2)), [0, 2, 6], True, "curve 0: a closed polygon needs at least 3 points, got 2"),
        (
            np.array([[0, 0], [1, 0], [0, 1], [0, 0], [np.nan, 0], [0, 1]]),
            [0, 3, 6],
            True,
            "curve 1: point 1 has a non-finite coordinate",
        ),
    ],
)
@pytest.mark.parametrize("as_array", [False, True], ids=["list", "int64 array"])
def test_bad_batches_name_the_curve_or_offset(coords, offsets, closed, message, as_array):
    # int64 offsets and bool flags go to the core in one call: it names what is wrong in the same words.
    offsets = np.asarray(offsets) if as_array else offsets
    closed = np.asarray(closed) if as_array and not isinstance(closed, str) else closed
    with pytest.raises(circlecut.InputError, match=message):
        circlecut.subdivide_many(coords, offsets, "lian4", 2, closed=closed)


@pytest.mark.parametrize("name", SCHEMES)
@settings(max_examples=10, deadline=None)
@given(parts=curves, flags=st.lists(st.booleans(), min_size=12, max_size=12), keep_ends=st.booleans())
def test_one_native_call_for_the_whole_array_equals_the_curve_by_curve_path(name, parts, flags, keep_ends):
    chosen = circlecut.scheme(name)
    closed = np.array(flags[: len(parts)])
    if any(len(p) < chosen.min_points(closed=c, keep_ends=keep_ends) for p, c in zip(parts, closed)):
        return
    coords = np.array([xy for p in parts for xy in p], dtype=np.float64)
    offsets = np.concatenate([[0], np.cumsum([len(p) for p in parts])]).astype(np.int64)
    whole, whole_offsets = circlecut.subdivide_many(coords, offsets, name, 2, closed=closed, keep_ends=keep_ends)
    arrays = [np.array(p, dtype=np.float64) for p in parts]
    each, each_offsets = circlecut.subdivide_many(arrays, None, name, 2, closed=closed, keep_ends=keep_ends)
    np.testing.assert_array_equal(whole, each)
    np.testing.assert_array_equal(whole_offsets, each_offsets)


def test_the_budget_counts_the_whole_batch():
    parts = [[[0, 0], [1, 0], [0, 1]]] * 10
    with pytest.raises(circlecut.InputError, match="would have 480 points after 4 levels, over the budget of 100"):
        circlecut.subdivide_many(parts, None, "chaikin", 4, max_points=100)
    coords, offsets = np.array(parts * 1, dtype=np.float64).reshape(-1, 2), np.arange(0, 31, 3)
    with pytest.raises(circlecut.TooManyPointsError, match=r"480 .*over the budget of 100"):
        circlecut.subdivide_many(coords, offsets, "chaikin", 4, max_points=100)
    with pytest.raises(circlecut.InputError, match="coords must be a list"):
        circlecut.subdivide_many(np.zeros((3, 2)), None)


def _midpoints(prev, p, q, following, t=0.5):
    return np.stack([p, p + t * (q - p)], 1)


def test_a_python_rule_pickles_for_workers_and_smooths_the_same_there():
    import pickle

    rule = circlecut.NonlinearScheme("mid", 2, _midpoints, vertex_slots=1, params={"t": 0.25})
    again = pickle.loads(pickle.dumps(rule))
    assert (again.name, again.arity, again.vertex_slots, again.params) == ("mid", 2, 1, {"t": 0.25})
    square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    np.testing.assert_array_equal(again.subdivide(square, 2), rule.subdivide(square, 2))
