"""Every scheme: linear masks against an independent convolution, circles kept, invariances, user rules."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import circlecut
from support import (
    ARITY,
    LINEAR,
    NONLINEAR,
    ON_CIRCLE,
    PAIR_DEGREE,
    ROUNDING,
    SCHEMES,
    VERTEX_SLOTS,
    convolve,
    doc_masks,
    lian4_weights_paper,
    registry_masks,
    regular,
    turn_sines,
)

coordinate = st.floats(-20, 20, allow_nan=False)
polygons = st.lists(st.tuples(coordinate, coordinate), min_size=3, max_size=9).map(np.array)


@pytest.mark.parametrize("name", LINEAR)
@pytest.mark.parametrize("closed,keep_ends", [(True, True), (False, True), (False, False)])
@settings(max_examples=25, deadline=None)
@given(p=polygons)
def test_linear_schemes_are_their_mask_convolution(name, closed, keep_ends, p):
    v, masks = registry_masks(name)
    expected = p
    for _ in range(3):
        expected = convolve(expected, v, masks, closed, keep_ends)
    got = circlecut.subdivide(p, name, 3, closed=closed, keep_ends=keep_ends)
    assert got.shape == expected.shape
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12 * (np.abs(p).max() + 1))
    if not closed and keep_ends:
        assert np.array_equal(got[0], p[0]) and np.array_equal(got[-1], p[-1])


def test_a_user_linear_scheme_runs_in_the_native_kernel():
    # The 6-point interpolating scheme (Dyn, Gregory, Levin), offsets −2..3: not built in.
    six = [{0: 1.0}, {-2: 3 / 256, -1: -25 / 256, 0: 150 / 256, 1: 150 / 256, 2: -25 / 256, 3: 3 / 256}]
    scheme = circlecut.LinearScheme(2, [list(m.items()) for m in six], name="six_point")
    assert scheme.vertex_slots == 1 and scheme.linear and scheme.interpolating and scheme.name == "six_point"
    p = regular(7, 2.0, 0.3) * [1.0, 0.6]
    for closed in (True, False):
        expected = p
        for _ in range(3):
            expected = convolve(expected, 1, six, closed)
        np.testing.assert_allclose(scheme.subdivide(p, 3, closed=closed), expected, rtol=0, atol=1e-13)


def test_user_linear_chaikin_equals_the_builtin():
    mine = circlecut.LinearScheme(2, [[(0, 0.75), (1, 0.25)], [(0, 0.25), (1, 0.75)]])
    p = regular(5)
    for closed in (True, False):
        np.testing.assert_array_equal(
            mine.subdivide(p, 4, closed=closed), circlecut.subdivide(p, "chaikin", 4, closed=closed)
        )


def paper_lian4(prev, p, q, following):
    """lian4 rewritten from the paper's trigonometric eq. (29), row by row, as a user rule."""
    out = np.empty((len(p), 2, 2))
    for k in range(len(p)):
        w = lian4_weights_paper(prev[k], p[k], q[k], following[k])
        if np.array_equal(p[k], q[k]):
            w = None
        w1, w2 = w or (0.25, 0.25)
        out[k] = [(1 - w1) * p[k] + w1 * q[k], w2 * p[k] + (1 - w2) * q[k]]
    return out


@pytest.mark.parametrize("closed", [True, False])
def test_a_user_nonlinear_rule_reproduces_native_lian4(closed):
    mine = circlecut.NonlinearScheme("paper_lian4", 2, paper_lian4)
    p = np.array([[0, 0], [4, 0], [5, 3], [3, 2.5], [1, 4], [1, 4]])
    np.testing.assert_allclose(
        mine.subdivide(p, 4, closed=closed), circlecut.subdivide(p, "lian4", 4, closed=closed), rtol=0, atol=1e-12
    )


EVEN = np.linspace(0, 2 * np.pi, 6, endpoint=False)
UNEVEN = np.array([0.0, 0.3, 1.4, 1.9, 3.5, 4.1, 5.6])


@pytest.mark.parametrize(
    "name,angles",
    [("lian3", EVEN), ("lian3b", EVEN), ("lian3b", UNEVEN), ("sabin_dodgson", EVEN), ("sabin_dodgson", UNEVEN)],
)
def test_circle_schemes_keep_points_of_one_circle_on_it(name, angles):
    centre, radius = np.array([0.3, -0.2]), 2.5
    p = centre + radius * np.column_stack([np.cos(angles), np.sin(angles)])
    out = circlecut.subdivide(p, name, 6)
    assert np.max(np.abs(np.linalg.norm(out - centre, axis=1) - radius)) / radius <= ON_CIRCLE


@pytest.mark.parametrize("n", range(3, 13))
def test_lian3_below_a_quarter_keeps_regular_polygons_on_their_circle(n):
    centre, radius = np.array([0.3, -0.2]), 2.5
    p = centre + radius * np.column_stack([np.cos(2 * np.pi * np.arange(n) / n), np.sin(2 * np.pi * np.arange(n) / n)])
    out = circlecut.subdivide(p, "lian3", 6, w=0.2)
    assert np.max(np.abs(np.linalg.norm(out - centre, axis=1) - radius)) / radius <= ON_CIRCLE
    assert np.all(np.diff(np.unwrap(np.arctan2(*(out - centre).T[::-1]))) > 0)  # in order along the circle


def test_lian3_at_a_third_folds_even_on_regular_polygons():
    # An edge between two much shorter ones gets its new points at sqrt(w) of it from each end, so they
    # cross when w >= 1/4; level 1 of lian3 makes such edges (arcs of 0.41, 0.18, 0.41 on a hexagon).
    # Hence the default w = 1/5 (docs/schemes.md §4.3); 1/3 was the default before.
    p = np.column_stack([np.cos(2 * np.pi * np.arange(5) / 5), np.sin(2 * np.pi * np.arange(5) / 5)])
    out = circlecut.subdivide(p, "lian3", 3, w=1 / 3)
    assert np.any(np.diff(np.unwrap(np.arctan2(out[:, 1], out[:, 0]))) < 0)


def test_lian3_at_a_third_folds_on_unevenly_spaced_circle_points():
    # Not a rounding problem: on uneven data the new points right_k and left_{k+1} of one edge come out
    # in the wrong order along the arc, so later circles pass through nearly coincident points.
    p = np.column_stack([np.cos(UNEVEN), np.sin(UNEVEN)])
    out = circlecut.subdivide(p, "lian3", 2, w=1 / 3)
    angles = np.unwrap(np.arctan2(out[:, 1], out[:, 0]))
    assert np.any(np.diff(angles) < 0)
    assert np.max(np.abs(np.linalg.norm(out, axis=1) - 1)) <= ON_CIRCLE  # still on the circle


def test_sabin_dodgson_check_value_both_ways():
    quad = np.array([[1, 1.1], [2.2, 0.5], [3, 1.5], [3.5, 2.9]])
    expected = [2.64619661516195, 0.8388990046231528]
    for q in (quad, quad[::-1]):
        out = circlecut.subdivide(q, "sabin_dodgson", 1, closed=False, keep_ends=False)
        np.testing.assert_allclose(out[3], expected, rtol=0, atol=1e-14)


def test_nasri_is_asymmetric_as_printed():
    square = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float)
    out = circlecut.subdivide(square, "nasri", 1)
    # On edge (1,1) → (−1,1): a cut of τ/2 = 0.2929 of the edge after the corner, 0.2071 before the next.
    np.testing.assert_allclose(out[:2], [[1 - 2 * 0.2928932188134524, 1], [-1 + 2 * 0.2071067811865476, 1]], atol=1e-15)


def edge_slots(name):
    return ARITY.get(name, 2) - VERTEX_SLOTS.get(name, 0)


@pytest.mark.parametrize("name", SCHEMES)
@settings(max_examples=20, deadline=None)
@given(p=polygons)
def test_reversal_gives_the_same_curve(name, p):
    if name == "nasri":
        return  # asymmetric as printed: see test_nasri_is_asymmetric_as_printed
    if name == "sabin_dodgson":
        # Its arithmetic is not mirror-symmetric bit for bit, so at its branch points (a zero chord, a
        # semicircle) the two directions can round to different branches.
        p = off_grid(p)
        assume(generic(p))
    if name in PAIR_DEGREE:
        # Two pairs at one point with opposite normals (a cusp of repeated points) have no average
        # normal that reversal keeps: f(x, −x) would have to be −f(x, −x). docs/schemes.md §6.
        assume(generic(p))
    scale = np.abs(p).max() + 1
    closed_fwd = circlecut.subdivide(p, name, 2)
    closed_back = circlecut.subdivide(p[::-1], name, 2)[::-1]
    # One level moves the last edge's points to the front (canonical order); two levels do it twice.
    shift = edge_slots(name) * (ARITY.get(name, 2) + 1)
    if name in PAIR_DEGREE:
        # Output j of a level sits at refined pair j + (m − 1)/2: reversed, a level shifts its pairs by
        # m, and by twice the shift of its input; pairs that start on the edges start one apart.
        start = 1 if name == "incircle_spline" else 0
        shift = 2 * (2 * start + PAIR_DEGREE[name]) + PAIR_DEGREE[name]
    np.testing.assert_allclose(np.roll(closed_fwd, shift, 0), closed_back, rtol=0, atol=ROUNDING * scale)
    open_fwd = circlecut.subdivide(p, name, 2, closed=False)
    open_back = circlecut.subdivide(p[::-1], name, 2, closed=False)[::-1]
    np.testing.assert_allclose(open_fwd, open_back, rtol=0, atol=ROUNDING * scale)


@pytest.mark.parametrize("name", SCHEMES)
@settings(max_examples=20, deadline=None)
@given(p=polygons, shift=st.integers(1, 8))
def test_cyclic_shift_shifts_the_output(name, p, shift):
    a = ARITY.get(name, 2)
    out = circlecut.subdivide(p, name, 2)
    np.testing.assert_array_equal(circlecut.subdivide(np.roll(p, -shift, 0), name, 2), np.roll(out, -shift * a * a, 0))


def off_grid(p):
    """``p`` moved by a fixed irregular pattern of 10⁻³: no exact right angles are left in it. For
    sabin_dodgson, where every right angle opposite an edge makes BC a diameter, s = 1 exactly, and
    √(1 − s) turns the last bit of rounding into 1e-8 of |BC| (docs/schemes.md §5)."""
    p = np.asarray(p, dtype=float)
    return p + 1e-3 * np.sin(1.7 * np.arange(p.size).reshape(p.shape) + 0.3)


def generic(p):
    """No turn, edge or right angle near the rules' branch points, which rounding could flip (a right
    angle is one for sabin_dodgson: the opposite edge of its circle is a diameter, s = 1)."""
    p = np.asarray(p)
    size = np.abs(p).max() + 1
    edges = np.roll(p, -1, 0) - p
    lengths = np.linalg.norm(edges, axis=1)
    if not (np.all(np.abs(turn_sines(p)) > 1e-6) and np.all(lengths > 1e-6 * size)):
        return False
    cosines = np.einsum("ij,ij->i", edges, np.roll(edges, 1, 0)) / (lengths * np.roll(lengths, 1))
    # No hairpins either: the cuts beside one make next-level turns near 0, whose sign rounding picks.
    return bool(np.all(np.abs(cosines) > 1e-6) and np.all(cosines > -math.cos(0.01)))


@pytest.mark.parametrize("name", NONLINEAR)
@settings(max_examples=20, deadline=None)
@given(
    p=polygons,
    angle=st.floats(0, 2 * math.pi),
    scale=st.floats(1e-3, 1e3),
    mirror=st.booleans(),
    shift=st.tuples(st.floats(-1e3, 1e3), st.floats(-1e3, 1e3)),
)
def test_nonlinear_schemes_commute_with_similarities(name, p, angle, scale, mirror, shift):
    p = off_grid(p) if name == "sabin_dodgson" else p
    assume(generic(p))
    m = scale * np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    if mirror:
        m = m @ np.diag([1.0, -1.0])

    def apply(x):
        return x @ m.T + np.asarray(shift)

    for closed in (True, False):
        got = circlecut.subdivide(apply(p), name, 2, closed=closed)
        expected = apply(circlecut.subdivide(p, name, 2, closed=closed))
        np.testing.assert_allclose(got, expected, rtol=0, atol=ROUNDING * (np.abs(expected).max() + 1))


@pytest.mark.parametrize("name", [n for n in NONLINEAR if n != "sabin_dodgson"])
@settings(max_examples=30, deadline=None)
@given(
    cells=st.lists(st.tuples(st.integers(-3, 3), st.integers(-3, 3)), min_size=3, max_size=9),
    quarter_turns=st.integers(0, 3),
    mirror=st.booleans(),
    power=st.integers(-3, 3),
    shift=st.tuples(st.integers(-5, 5), st.integers(-5, 5)),
)
def test_degenerate_input_commutes_with_exact_similarities(name, cells, quarter_turns, mirror, power, shift):
    # Repeated, collinear and reflex vertices take the same branches when the map is exact in float64.
    # Not sabin_dodgson: grid data is full of right angles, where its s = 1 exactly and √(1 − s)
    # turns the last bit of rounding into 1e-8 of an edge (docs/schemes.md §5).
    p = np.array(cells, dtype=float)
    m = np.linalg.matrix_power(np.array([[0.0, -1.0], [1.0, 0.0]]), quarter_turns) * 2.0**power
    if mirror:
        m = m @ np.diag([1.0, -1.0])

    def apply(x):
        return x @ m.T + np.asarray(shift, dtype=float)

    for closed in (True, False):
        got = circlecut.subdivide(apply(p), name, 2, closed=closed)
        expected = apply(circlecut.subdivide(p, name, 2, closed=closed))
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", LINEAR)
@settings(max_examples=20, deadline=None)
@given(p=polygons, m=st.lists(st.floats(-3, 3), min_size=4, max_size=4), shift=st.tuples(coordinate, coordinate))
def test_linear_schemes_commute_with_affine_maps(name, p, m, shift):
    m = np.array(m).reshape(2, 2)
    if abs(m[0, 0] * m[1, 1] - m[0, 1] * m[1, 0]) < 1e-3:
        return
    for closed in (True, False):
        got = circlecut.subdivide(p @ m.T + shift, name, 3, closed=closed)
        expected = circlecut.subdivide(p, name, 3, closed=closed) @ m.T + shift
        np.testing.assert_allclose(got, expected, rtol=0, atol=ROUNDING * (np.abs(expected).max() + 1))


def test_registry_lists_every_scheme_with_its_metadata():
    infos = {info["name"]: info for info in circlecut.schemes()}
    assert list(infos) == SCHEMES
    assert infos["lian4"]["preserves"] == "incircle" and not infos["lian4"]["linear"]
    assert {p["name"]: p["default"] for p in infos["lian4"]["params"]} == {"kappa": 1.0, "eps": 1e-12}
    assert infos["quartic3"]["arity"] == 3 and infos["lian3"]["arity"] == 3
    for name, info in infos.items():
        scheme = circlecut.scheme(name)
        assert scheme.arity == info["arity"] and scheme.linear == info["linear"]
        assert scheme.params == {p["name"]: p["default"] for p in info["params"]}
        assert scheme.info()["equations"] == info["equations"] and scheme.info()["values"] == scheme.params
    assert circlecut.scheme("lian4", kappa=0.5).info()["values"]["kappa"] == 0.5
    custom = circlecut.LinearScheme(2, [[(0, 0.75), (1, 0.25)], [(0, 0.25), (1, 0.75)]], name="mine").info()
    assert custom["name"] == "mine" and custom["linear"] and custom["rules"][1] == [(0, 0.25), (1, 0.75)]


def test_the_registry_masks_are_the_docs_masks():
    # Each linear scheme's entry (what the convolution test above replays) against docs/schemes.md §2.
    written = doc_masks()
    assert sorted(written) == sorted(LINEAR), "every linear scheme has its row in docs/schemes.md §2"
    for name in LINEAR:
        (v, masks), (doc_v, doc) = registry_masks(name), written[name]
        assert v == doc_v, name
        assert len(masks) == len(doc), name
        for slot, doc_slot in zip(masks, doc):
            assert {o for o, w in slot.items() if w} == {o for o, w in doc_slot.items() if w}, name
            assert all(abs(slot.get(o, 0.0) - w) < 1e-15 for o, w in doc_slot.items()), name


# A convex pentagon with no incircle and no circumcircle; points of the unit circle at uneven angles
# (no gap of 160° or more, which sabin_dodgson's caveat excludes); the 3-4-5 triangle, whose incircle
# has centre (1, 1) and radius 1.
PENTAGON = np.array([[0.0, 0.0], [3.0, -0.5], [4.5, 1.5], [2.5, 3.5], [-0.5, 2.0]])
_DEGREES = np.radians([0.0, 50.0, 130.0, 200.0, 290.0])
ON_UNIT_CIRCLE = np.column_stack([np.cos(_DEGREES), np.sin(_DEGREES)])
TRIANGLE = np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 3.0]])


@pytest.mark.parametrize("name", SCHEMES)
def test_a_scheme_interpolates_exactly_when_its_entry_says_so(name):
    curve = circlecut.subdivide(PENTAGON, name, 3)
    gaps = [float(np.hypot(*(curve - p).T).min()) for p in PENTAGON]
    if circlecut.scheme(name).interpolating:
        assert max(gaps) < 1e-12
    else:
        assert max(gaps) > 1e-3


@pytest.mark.parametrize("name", SCHEMES)
def test_a_scheme_keeps_circles_exactly_as_its_entry_says(name):
    preserves = next(i["preserves"] for i in circlecut.schemes() if i["name"] == name)
    on_circle = np.hypot(*circlecut.subdivide(ON_UNIT_CIRCLE, name, 5).T)
    toward_incircle = np.hypot(*(circlecut.subdivide(TRIANGLE, name, 8) - 1.0).T) - 1.0
    assert (np.abs(on_circle - 1).max() < 1e-9) == (preserves == "circumcircle"), np.abs(on_circle - 1).max()
    assert (np.abs(toward_incircle).max() < 1e-3) == (preserves == "incircle"), np.abs(toward_incircle).max()


def test_schemes_are_immutable_and_with_params_makes_a_new_one():
    base = circlecut.scheme("lian4")
    tight = base.with_params(kappa=0.9)
    assert base.params["kappa"] == 1.0 and tight.params["kappa"] == 0.9 and base != tight
    assert tight == circlecut.scheme("lian4", kappa=0.9) and hash(tight) == hash(circlecut.scheme("lian4", kappa=0.9))
    with pytest.raises(AttributeError):
        base.name = "other"
    np.testing.assert_array_equal(
        circlecut.subdivide(regular(4), tight, 3), circlecut.subdivide(regular(4), "lian4", 3, kappa=0.9)
    )


def test_levels_zero_returns_a_copy_and_step_is_one_level():
    p = regular(5)
    out = circlecut.subdivide(p, "lian4", 0)
    assert out is not p and np.array_equal(out, p) and out.dtype == np.float64
    np.testing.assert_array_equal(circlecut.scheme("lian4").step(p), circlecut.subdivide(p, "lian4", 1))


@pytest.mark.parametrize("name", SCHEMES)
@pytest.mark.parametrize("closed", [True, False])
def test_results_do_not_depend_on_where_the_curve_is(name, closed):
    # A 10 m polyline at UTM-sized coordinates: the rules see it in a frame centred on it, so the kept
    # ends' straight stubs and collinear runs take the same branches as at the origin.
    p = np.array([[0, 0], [3, 0], [6, 0], [8, 2], [9, 5], [7, 8], [4, 9]], dtype=float)
    far = np.array([512_345.25, 4_201_077.5])
    here = circlecut.subdivide(p, name, 5, closed=closed)
    there = circlecut.subdivide(p + far, name, 5, closed=closed)
    assert np.abs(there - far - here).max() <= 4 * np.spacing(far).max()


@pytest.mark.parametrize("name", ["lian4", "ratbez", "nasri"])
def test_kept_ends_run_straight_whatever_the_rotation(name):
    # The stub from a kept end along the first edge is straight by construction, so on a first edge of
    # 1e-5 of the curve, whose stub rounding passes for a turn above lian4's ε, every angle takes the
    # straight branch there. (Deeper levels of this curve meet lian4's own discontinuity: a tiny turn
    # cuts two points nearly onto each other, whose next turn rounding decides.)
    p = np.array([[0.0, 0.0], [0.0, 1e-5], [1.0, 1.0], [2.0, 0.3], [2.2, 1.5]])
    here = circlecut.subdivide(p, name, 2, closed=False)
    for angle in np.linspace(0.1, 6.2, 24):
        m = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
        there = circlecut.subdivide(p @ m.T, name, 2, closed=False) @ m
        np.testing.assert_allclose(there, here, rtol=0, atol=1e-11)
        deeper = circlecut.subdivide(p @ m.T, name, 3, closed=False)
        stub = circlecut.subdivide(p @ m.T, name, 2, closed=False)[:5]
        cuts = np.concatenate(
            [
                [stub[0]],
                np.stack([0.75 * stub[:-1] + 0.25 * stub[1:], 0.25 * stub[:-1] + 0.75 * stub[1:]], 1).reshape(-1, 2),
            ]
        )
        # Chaikin's cuts wherever both ends are on the stub (the last cut leans on the junction vertex).
        np.testing.assert_allclose(deeper[:8], cuts[:8], rtol=0, atol=1e-15)


@pytest.mark.parametrize("name", ["lian3", "lian3b"])
@pytest.mark.parametrize("bend", [1e-9, -1e-9, 3e-12])
def test_bending_a_straight_run_moves_the_curve_continuously(name, bend):
    # A straight run, then the same run with its middle vertex bent by `bend` radians: the turn sine
    # crosses ε = 1e-12 between them, and the curve may move only by as much as the bend moves it.
    straight = np.array([[0.0, 0.0], [1.0, 0.0], [2.5, 0.0], [3.0, 0.0], [4.2, 0.0]])
    bent = straight.copy()
    bent[3:] = straight[2] + (straight[3:] - straight[2]) @ np.array(
        [[math.cos(bend), math.sin(bend)], [-math.sin(bend), math.cos(bend)]]
    )
    a = circlecut.subdivide(straight, name, 3, closed=False)
    b = circlecut.subdivide(bent, name, 3, closed=False)
    assert np.abs(a - b).max() < 1e-8 * 1.5  # 1.5: the longest edge
