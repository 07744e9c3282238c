"""circle_spline and incircle_spline (docs/schemes.md §6): against a reference written from the
contract's trigonometric formulas, and the targets of the two schemes: circles kept to 1e-13, curvature
that settles, degrees 2 … 7, threads, bad input."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import circlecut
from support import ON_CIRCLE, cross, tangent_polygon

QUADRILATERAL = np.array([[0.0, 0.0], [4.0, 0.0], [5.0, 3.0], [1.0, 4.0]])
SCHEMES = ["circle_spline", "incircle_spline"]


# -- the reference: the contract's formulas, with angles and trigonometry ----------------------------


def rotate(v, a):
    c, s = math.cos(a), math.sin(a)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def reference_average(a, b, w=0.5):
    """CA_w of two (p, n) pairs: p0 + [sin(wθ/2) / sin(θ/2)] R((w − 1)θ/2) d, n0 turned by wθ."""
    (p0, n0), (p1, n1) = a, b
    theta = math.atan2(cross(n0, n1), float(np.dot(n0, n1)))
    d = p1 - p0
    if abs(theta) < 1e-300:
        return p0 + w * d, n0
    return p0 + math.sin(w * theta / 2) / math.sin(theta / 2) * rotate(d, (w - 1) * theta / 2), rotate(n0, w * theta)


def reference_level(pairs, m, closed, keep_ends):
    refined = []
    for i, q in enumerate(pairs):
        refined.append(q)
        if i + 1 < len(pairs):
            refined.append(reference_average(q, pairs[i + 1]))
        elif closed:
            refined.append(reference_average(q, pairs[0]))
    for _ in range(m - 1):
        count = len(refined) if closed else len(refined) - 1
        refined = [reference_average(refined[j], refined[(j + 1) % len(refined)]) for j in range(count)]
    return [pairs[0], *refined, pairs[-1]] if (not closed and keep_ends) else refined


def reference_circle_spline_start(points, closed):
    """Each vertex with the normal of the circle through it and its neighbours: the contract's
    tangent angle(u) + atan2(|u| sin τ, |v| + |u| cos τ), turned −90°."""
    n, out = len(points), []
    for k in range(n):
        if closed:
            prev, nxt = points[k - 1], points[(k + 1) % n]
        else:  # the mirror phantoms of an open polygon lie on the circle of the first (last) three
            prev = points[k - 1] if k > 0 else mirror(points[2], points[0], points[1])
            nxt = points[k + 1] if k + 1 < n else mirror(points[n - 3], points[n - 1], points[n - 2])
        u, v = points[k] - prev, nxt - points[k]
        tau = math.atan2(cross(u, v), float(np.dot(u, v)))
        lu, lv = np.linalg.norm(u), np.linalg.norm(v)
        angle = math.atan2(u[1], u[0]) + math.atan2(lu * math.sin(tau), lv + lu * math.cos(tau))
        out.append((points[k], np.array([math.sin(angle), -math.cos(angle)])))
    return out


def mirror(q, a, b):
    """``q`` reflected in the perpendicular bisector of ``ab``."""
    d = b - a
    return q - d * 2 * np.dot(q - (a + b) / 2, d) / np.dot(d, d)


def reference_incircle_start(points):
    """One pair per edge of a closed polygon: the touch point at L cot h₀ / (cot h₀ + cot h₁) from
    P_k (h: half the interior angle), with the edge's normal; the midpoint where the turns differ."""
    n, out = len(points), []
    for k in range(n):
        p, q = points[k], points[(k + 1) % n]
        turns = []
        for i in (k, k + 1):
            u, v = points[i % n] - points[i - 1], points[(i + 1) % n] - points[i % n]
            turns.append(math.atan2(cross(u, v), float(np.dot(u, v))))
        edge = q - p
        if turns[0] * turns[1] > 0:
            h0, h1 = (math.pi - abs(turns[0])) / 2, (math.pi - abs(turns[1])) / 2
            f = (1 / math.tan(h0)) / (1 / math.tan(h0) + 1 / math.tan(h1))
        else:
            f = 0.5
        out.append((p + f * edge, np.array([edge[1], -edge[0]]) / np.linalg.norm(edge)))
    return out


def reference(points, name, levels, m=3, closed=True, keep_ends=True):
    points = np.asarray(points, dtype=float)
    pairs = (
        reference_circle_spline_start(points, closed) if name == "circle_spline" else reference_incircle_start(points)
    )
    for _ in range(levels):
        pairs = reference_level(pairs, m, closed, keep_ends)
    return np.array([p for p, _ in pairs])


#: Tangential polygons of the unit circle: the tangents at angles whose gaps are all under 160°.
convex = (
    st.lists(st.floats(0.3, 2.0), min_size=3, max_size=8)
    .map(lambda gaps: np.array(gaps) / sum(gaps) * 2 * math.pi)
    .filter(lambda gaps: gaps.max() < math.radians(160))
    .map(lambda gaps: tangent_polygon(np.cumsum(gaps)))
)


@pytest.mark.parametrize("name", SCHEMES)
@pytest.mark.parametrize("m", [2, 3, 5, 7])
def test_the_core_is_the_contract_s_formulas(name, m):
    rng = np.random.default_rng(m)
    for shape in (QUADRILATERAL, rng.normal(size=(7, 2)), np.array([[0, 0], [4, 0], [1, 3.0]])):
        got = circlecut.subdivide(shape, name, 3, degree=m)
        np.testing.assert_allclose(got, reference(shape, name, 3, m), rtol=0, atol=1e-12 * np.abs(shape).max())


@pytest.mark.parametrize("keep_ends", [True, False])
def test_open_circle_spline_is_the_contract_s_formulas(keep_ends):
    line = np.array([[0, 0], [1, 0.3], [2.5, 0.2], [3, 1.5], [4, 1], [5, 2.0]])
    got = circlecut.subdivide(line, "circle_spline", 3, closed=False, keep_ends=keep_ends)
    expected = reference(line, "circle_spline", 3, closed=False, keep_ends=keep_ends)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12 * 5)


# -- the targets -------------------------------------------------------------------------------------


@settings(max_examples=20, deadline=None)
@given(
    polygon=convex,
    m=st.integers(2, 5),
    radius=st.floats(0.01, 100),
    centre=st.tuples(st.floats(-50, 50), st.floats(-50, 50)),
)
def test_incircle_spline_keeps_the_hidden_incircle_of_tangential_polygons(polygon, m, radius, centre):
    # A tangential polygon of the unit circle, scaled and moved: 12 levels stay on its incircle. Relative
    # to the coordinates' size: a small circle far from the origin is only given to their rounding.
    shape = polygon * radius + np.array(centre)
    curve = circlecut.subdivide(shape, "incircle_spline", 12, degree=m)
    size = max(radius, np.abs(shape).max())
    deviation = np.abs(np.hypot(*(curve - np.array(centre)).T) - radius).max() / size
    assert deviation <= ON_CIRCLE, deviation


@settings(max_examples=20, deadline=None)
@given(
    angles=st.lists(st.floats(0, 2 * math.pi), min_size=3, max_size=9, unique=True),
    m=st.integers(2, 7),
    radius=st.floats(0.01, 100),
)
def test_circle_spline_keeps_irregular_samples_of_a_circle_on_it(angles, m, radius):
    angles = np.sort(angles)
    gaps = np.diff(np.concatenate([angles, angles[:1] + 2 * math.pi]))
    if gaps.min() < 1e-3 or gaps.max() > math.pi - 1e-3:
        return  # samples closer than that, or a gap of half the circle, are not a polygon of the circle
    centre = np.array([3.0, -7.0])
    samples = centre + radius * np.column_stack([np.cos(angles), np.sin(angles)])
    curve = circlecut.subdivide(samples, "circle_spline", 10, degree=m)
    size = max(radius, np.abs(samples).max())  # as above: the samples are only given to their rounding
    assert np.abs(np.hypot(*(curve - centre).T) - radius).max() / size <= ON_CIRCLE


@pytest.mark.parametrize("keep_ends", [True, False])
@pytest.mark.parametrize("m", [2, 3, 5])
def test_an_open_arc_stays_on_its_circle(keep_ends, m):
    angles = np.array([0.1, 0.5, 0.6, 1.4, 2.0, 2.2, 3.0])
    arc = 2.0 * np.column_stack([np.cos(angles), np.sin(angles)])
    curve = circlecut.subdivide(arc, "circle_spline", 10, degree=m, closed=False, keep_ends=keep_ends)
    assert np.abs(np.hypot(*curve.T) - 2.0).max() / 2.0 <= ON_CIRCLE
    if keep_ends:
        assert np.array_equal(curve[0], arc[0]) and np.array_equal(curve[-1], arc[-1])


def _curvature(points):
    a, b, c = points, np.roll(points, -1, 0), np.roll(points, -2, 0)
    return (
        2
        * cross(b - a, c - b)
        / (np.linalg.norm(b - a, axis=1) * np.linalg.norm(c - b, axis=1) * np.linalg.norm(c - a, axis=1))
    )


@pytest.mark.parametrize("name", SCHEMES)
@pytest.mark.parametrize("m", [3, 4, 5])
def test_curvature_settles_and_its_jumps_halve(name, m):
    k = {level: _curvature(circlecut.subdivide(QUADRILATERAL, name, level, degree=m)) for level in range(6, 11)}
    largest = {level: np.abs(v).max() for level, v in k.items()}
    assert abs(largest[10] - largest[9]) <= 1e-5 * largest[10], largest
    jumps = {level: np.abs(np.diff(np.concatenate([v, v[:1]]))).max() for level, v in k.items()}
    for level in range(7, 11):
        assert jumps[level] <= 0.55 * jumps[level - 1], jumps


def test_lian4_s_curvature_does_not_settle_where_incircle_spline_s_does():
    # The reason for the schemes (docs/findings.md): lian4 keeps the same circles, G1 only.
    lian4 = [np.abs(_curvature(circlecut.subdivide(QUADRILATERAL, "lian4", level))).max() for level in (8, 10)]
    ours = [np.abs(_curvature(circlecut.subdivide(QUADRILATERAL, "incircle_spline", level))).max() for level in (8, 10)]
    assert lian4[1] > 1.1 * lian4[0] and abs(ours[1] - ours[0]) < 1e-5 * ours[1]


@pytest.mark.parametrize("name", SCHEMES)
def test_threads_change_nothing_bit_for_bit(name):
    ring = np.column_stack([np.cos(np.linspace(0, 6.2, 70_000)), np.sin(np.linspace(0, 6.2, 70_000)) * 0.6])
    one = circlecut.subdivide(ring, name, 2, threads=1)
    np.testing.assert_array_equal(one, circlecut.subdivide(ring, name, 2, threads=2))
    many, _ = circlecut.subdivide_many([ring[:50_000], ring[50_000:]], None, name, 2, threads=2)
    np.testing.assert_array_equal(many[: 4 * 50_000], circlecut.subdivide(ring[:50_000], name, 2, threads=1))


@pytest.mark.parametrize("name", SCHEMES)
@pytest.mark.parametrize("degree", [1, 8, 2.5, float("nan"), -3])
def test_a_degree_outside_2_to_7_or_not_whole_is_refused(name, degree):
    with pytest.raises(
        circlecut.InputError, match=r"degree = .* is out of range, expected a whole number in 2 \.\.\. 7"
    ):
        circlecut.subdivide(QUADRILATERAL, name, 2, degree=degree)


@pytest.mark.parametrize("name", SCHEMES)
def test_hairpins_and_repeated_points_give_finite_points(name):
    for shape in (
        [[0, 0], [1, 0], [0, 0], [1, 0]],  # hairpins both ways
        [[0, 0], [0, 0], [0, 0], [2, 1]],  # a run of repeats
        [[0, 0], [0, 0], [0, 0]],  # one point
        [[0, 0], [3, 0], [3, 1e-300], [0, 1e-300]],  # a needle
    ):
        for closed in (True, False):
            for m in (2, 3, 7):
                try:
                    out = circlecut.subdivide(shape, name, 4, closed=closed, degree=m)
                except circlecut.errors.TooFewPointsError:
                    continue
                assert np.isfinite(out).all()


def test_open_polygons_too_short_for_a_degree_say_how_many_points_they_need():
    line = [[0, 0], [1, 1], [2, 0]]
    with pytest.raises(circlecut.errors.TooFewPointsError, match="an open polygon needs at least 6 points, got 3"):
        circlecut.subdivide(line, "circle_spline", 1, closed=False, degree=7)
    assert circlecut.scheme("incircle_spline", degree=5).min_points(closed=False, keep_ends=False) == 7
    assert len(circlecut.subdivide(line, "circle_spline", 0, closed=False, degree=7)) == 3  # no level, no curve asked


@pytest.mark.parametrize("name", SCHEMES)
def test_tolerance_restarts_from_the_input(name):
    # Levels carry normals, so the next level of a tolerance search comes from the input again.
    shapely = pytest.importorskip("shapely")
    out = circlecut.subdivide(QUADRILATERAL, name, tolerance=1e-4)
    finer = circlecut.subdivide(QUADRILATERAL, name, 12)
    assert shapely.hausdorff_distance(shapely.LinearRing(out), shapely.LinearRing(finer)) <= 1e-4
    assert len(out) < len(finer) / 16
