"""Bad input (docs/schemes.md §10) from Python: a typed error that names the problem, never a crash or NaN."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import circlecut
from support import SCHEMES

SQUARE = [[1, 1], [-1, 1], [-1, -1], [1, -1]]


@pytest.mark.parametrize(
    "points,message",
    [
        ([[0, 0], [1, 0], [float("nan"), 1]], "point 2 has a non-finite coordinate"),
        ([[0, 0], [float("inf"), 0], [1, 1]], "point 1 has a non-finite coordinate"),
        ([[0, 0], [1, 0]], "closed polygon needs at least 3 points, got 2"),
        ([], r"shape \(n, 2\), got shape \(0,\)"),
        (np.zeros((0, 2)), "needs at least 3 points, got 0"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], r"shape \(n, 2\), got shape \(3, 3\)"),
        ([0, 1, 2, 3], r"shape \(n, 2\), got shape \(4,\)"),
        (np.zeros((2, 3, 2)), r"shape \(n, 2\)"),
        ([[0, 0], [1], [2, 2]], r"array of real numbers"),
        ([["a", "b"], ["c", "d"], ["e", "f"]], "real numbers"),
        ([[1j, 0], [1, 0], [0, 1]], "real numbers, got dtype complex"),
        ([[0, 0], [1, None], [0, 1]], "real numbers: point 1 has None"),
        ([[True, False], [False, True], [True, True]], "real numbers, got dtype bool"),
        ("0,0 1,0 0,1", "real numbers"),
    ],
)
def test_bad_points(points, message):
    with pytest.raises(circlecut.InputError, match=message):
        circlecut.subdivide(points, "lian4", 2)


def test_open_needs_two_points():
    with pytest.raises(circlecut.InputError, match="open polygon needs at least 2 points, got 1"):
        circlecut.subdivide([[0, 0]], "chaikin", 1, closed=False)


def test_input_error_is_a_value_error():
    assert issubclass(circlecut.InputError, ValueError)


@pytest.mark.parametrize("levels", [-1, 1.5, True, "3"])
def test_bad_levels(levels):
    with pytest.raises(circlecut.InputError, match="levels must be a whole number >= 0"):
        circlecut.subdivide(SQUARE, "lian4", levels)


def test_levels_left_out_means_one():
    np.testing.assert_array_equal(circlecut.subdivide(SQUARE, "lian4"), circlecut.subdivide(SQUARE, "lian4", 1))
    np.testing.assert_array_equal(circlecut.subdivide(SQUARE, "lian4", None), circlecut.subdivide(SQUARE, "lian4", 1))


@pytest.mark.parametrize(
    "scheme,params,message",
    [
        ("lian4", {"kappa": 0}, "kappa = 0 is out of range"),
        ("lian4", {"kappa": -2.5}, "kappa = -2.5 is out of range"),
        ("lian4", {"kappa": "big"}, "kappa must be a real number"),
        ("lian4", {"eps": -1e-3}, "eps = -0.001 is out of range"),
        ("dlg4", {"w": 0}, r"w = 0 is out of range, expected a number in \(0, 1\)"),
        ("lian3", {"w": 1}, "w = 1 is out of range"),
        ("lian3b", {"w": 1.5}, "w = 1.5 is out of range"),
        ("lian3b", {"w": float("nan")}, "w = NaN is out of range"),
        ("chaikin", {"kappa": 1}, 'chaikin has no parameter "kappa"'),
        ("lian4", {"w": 0.5}, 'lian4 has no parameter "w" \\(it takes: kappa, eps\\)'),
    ],
)
def test_bad_parameters(scheme, params, message):
    with pytest.raises(circlecut.InputError, match=message):
        circlecut.subdivide(SQUARE, scheme, 1, **params)


def test_unknown_scheme_lists_the_known_ones():
    with pytest.raises(circlecut.InputError, match=r'unknown scheme "lian5" \(known: chaikin, dlg4'):
        circlecut.subdivide(SQUARE, "lian5")
    with pytest.raises(circlecut.InputError, match="scheme must be a name or a scheme object"):
        circlecut.subdivide(SQUARE, 42)


def test_point_budget_is_checked_before_any_work():
    with pytest.raises(
        circlecut.InputError, match="would have 4194304 points after 20 levels, over the budget of 1000000"
    ):
        circlecut.subdivide(SQUARE, "lian4", 20, max_points=1_000_000)
    with pytest.raises(circlecut.InputError, match="over the budget of 50000000 points"):
        circlecut.subdivide(SQUARE, "lian4", 24)
    with pytest.raises(circlecut.InputError, match="levels = 10000 is too many: at most 64"):
        circlecut.subdivide(SQUARE, "chaikin", 10_000)
    assert len(circlecut.subdivide(SQUARE, "chaikin", 2, max_points=16)) == 16


def test_bad_linear_rules():
    with pytest.raises(circlecut.InputError, match=r"slot 1: weights sum to 0\.9, not 1"):
        circlecut.LinearScheme(2, [[(0, 1.0)], [(0, 0.5), (1, 0.4)]])
    with pytest.raises(circlecut.InputError, match="arity 3 needs 3 slots, got 2"):
        circlecut.LinearScheme(3, [[(0, 1.0)], [(1, 1.0)]])
    with pytest.raises(circlecut.InputError, match="lists of \\(offset, weight\\) pairs"):
        circlecut.LinearScheme(2, [[0.5], [1.0]])


def test_bad_user_nonlinear_rules():
    wrong_shape = circlecut.NonlinearScheme("bad", 2, lambda a, p, q, b: p)
    with pytest.raises(circlecut.InputError, match=r"bad: the rule returned shape \(4, 2\), expected \(4, 2, 2\)"):
        wrong_shape.subdivide(SQUARE)
    nan_rule = circlecut.NonlinearScheme("nan", 2, lambda a, p, q, b: np.stack([p, p / 0.0], 1))
    with (
        pytest.raises(circlecut.InputError, match="nan: the rule returned a non-finite point at level 0"),
        np.errstate(all="ignore"),
    ):
        nan_rule.subdivide([[0, 0], [1, 0], [1, 1]])
    with pytest.raises(circlecut.InputError, match="rule must be callable"):
        circlecut.NonlinearScheme("x", 2, None)


values = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.sampled_from([1e308, -1e308, 5e-324, 1e-310]))


@settings(max_examples=150, deadline=None)
@given(
    st.lists(st.tuples(values, values), min_size=0, max_size=8),
    st.integers(0, 4),
    st.booleans(),
    st.sampled_from(SCHEMES),
)
def test_any_input_gives_an_input_error_or_finite_points(cells, levels, closed, name):
    try:
        out = circlecut.subdivide(np.array(cells, dtype=float).reshape(-1, 2), name, levels, closed=closed)
    except circlecut.InputError:
        return
    assert np.isfinite(out).all()


@pytest.mark.parametrize(
    "settings, error, message",
    [
        ({"closed": "no"}, circlecut.InputError, "closed must be True or False, got 'no'"),
        (
            {"closed": np.array([True])},
            circlecut.InputError,
            r"closed must be True or False, got an array of shape \(1,\)",
        ),
        ({"window": 3}, circlecut.UnknownParameterError, 'lian4 has no parameter "window"'),
        ({"kappa": np.zeros(64)}, circlecut.InputError, r"kappa must be a real number, got an array of shape \(64,\)"),
        ({"kappa": list(range(1000))}, circlecut.InputError, r"got \[0, 1, 2, .*\.\.\.$"),
    ],
)
def test_a_wrong_argument_is_named_in_one_short_line(settings, error, message):
    with pytest.raises(error, match=message) as caught:
        circlecut.subdivide([[0, 0], [1, 0], [1, 1]], "lian4", 1, **settings)
    assert "\n" not in str(caught.value) and len(str(caught.value)) < 200


def test_a_scheme_name_that_is_not_text_the_core_can_take_is_unknown_not_a_crash():
    with pytest.raises(circlecut.UnknownSchemeError, match=r'unknown scheme "\\ud800" \(known: chaikin'):
        circlecut.scheme("\ud800")


def test_errors_are_data_and_their_message_is_rendered_from_it():
    import pickle

    coords = np.array([[0, 0], [1, 0], [0, 1], [0, 0], [2, 0], [np.inf, 1]], dtype=float)
    with pytest.raises(circlecut.NonFiniteError) as caught:
        circlecut.subdivide_many(coords, [0, 3, 6], "lian4", 1)
    error = caught.value
    # The core's fields, not text to parse: the kind, the curve, the point, and each value.
    assert (error.kind, error.curve, error.index) == ("non_finite", 1, 2)
    assert error.values == {"index": "2", "x": "inf", "y": "1"}
    assert error.detail == "point 2 has a non-finite coordinate (inf, 1)"
    assert str(error) == f"curve 1: {error.detail}"
    # Placed anew by a caller, the detail and the values stay; no text is stripped or re-parsed.
    placed = circlecut.errors.relabel(error, "feature 4: Polygon ring 0", 9)
    assert str(placed) == f"feature 4: Polygon ring 0: {error.detail}" and placed.curve == 9
    in_file = circlecut.errors.in_source(placed, "map.geojson")
    assert str(in_file) == f"map.geojson: feature 4: Polygon ring 0: {error.detail}"
    assert type(in_file) is circlecut.NonFiniteError and in_file.values == error.values
    # Every field survives pickling (an error raised on a Dask worker).
    again = pickle.loads(pickle.dumps(in_file))
    assert (type(again), str(again), again.values, again.index) == (type(in_file), str(in_file), error.values, 2)


def test_a_document_names_the_curve_by_its_label_once():
    document = circlecut.formats.read(
        '{"type": "Feature", "properties": {}, "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 0]]}}',
        "geojson",
    )
    document.curves[0].points = np.array([[0.0, 0.0], [np.nan, 0.0]])
    with pytest.raises(circlecut.NonFiniteError) as caught:
        circlecut.smooth_curves(document.curves, "lian4", 1)
    message = str(caught.value)
    assert message.count(document.curves[0].where) == 1 and "curve 0" not in message, message
    assert caught.value.index == 1
