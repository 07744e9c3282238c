"""``docs/findings.md``: every figure measured by ``circlecut.analysis``, each paper claim beside what
was measured. Written by ``circlecut findings docs/findings.md`` (``make findings``); every number in
it comes from the run that wrote it."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._native import __version__
from ..analysis import (
    curvature,
    fit_circle,
    incircle,
    radial_deviation,
    smoothness,
    tangency_error,
    turning_angles,
)
from ..api import subdivide
from ..formats.files import write_atomic
from ..subdivision import LinearScheme, schemes
from ..subdivision import scheme as make_scheme
from . import shapes as ex

NAMES = [info["name"] for info in schemes()]
CIRCLE_LEVELS = 6
REGULAR = range(3, 9)
ISOSCELES = np.array([[0.0, 0.0], [4.0, 0.0], [2.0, 3.0]])


def _e(x: float) -> str:
    return "0" if x == 0 else f"{x:.1e}"


def _levels(name: str, binary: int) -> int:
    return binary - 2 if make_scheme(name).arity == 3 else binary


def _circumcircle(points: ArrayLike) -> tuple[np.ndarray, float]:
    return fit_circle(points)  # exact for points on one circle


def circle_table() -> tuple[list[str], dict[str, Any]]:
    rows, worst = [], {}
    tri_in, tri_out = incircle(ex.SCALENE_TRIANGLE), _circumcircle(ex.SCALENE_TRIANGLE)
    assert tri_in is not None  # every triangle has an incircle
    for name in NAMES:
        levels = _levels(name, CIRCLE_LEVELS)
        tangency, radial = [], []
        for n in REGULAR:
            p = ex.regular(n, 2.0, 0.3) + [0.4, -0.7]
            curve = subdivide(p, name, levels)
            tangency.append(tangency_error(curve, [0.4, -0.7], 2.0 * math.cos(math.pi / n)))
            radial.append(radial_deviation(curve, [0.4, -0.7], 2.0))
        curve = subdivide(ex.SCALENE_TRIANGLE, name, levels)
        t_tri, r_tri = tangency_error(curve, *tri_in), radial_deviation(curve, *tri_out)
        worst[name] = (max(tangency), t_tri, max(radial), r_tri)
        rows.append(
            f"| {name} | {make_scheme(name).preserves} | {levels} | {_e(max(tangency))} | {_e(t_tri)} | "
            f"{_e(max(radial))} | {_e(r_tri)} |"
        )
    return rows, worst


def smoothness_table(polygon: ArrayLike, label: str) -> tuple[list[str], dict[str, Any]]:
    rows, figures = [], {}
    for name in NAMES:
        levels = _levels(name, 8)
        f = smoothness(name, polygon, levels)
        figures[name] = f
        k = f.curvature_max
        rows.append(
            f"| {name} | {levels} | {f.exponent:.2f} | {f.rates[1][-1]:.2f} / {f.rates[2][-1]:.2f} / "
            f"{f.rates[3][-1]:.2f} | {f.angle_decay:.3f} | {k[-3]:.3g}, {k[-2]:.3g}, {k[-1]:.3g} | "
            f"{'yes' if f.curvature_bounded else 'no'} |"
        )
    return rows, figures


def theorem1_bounds(samples: int = 4000, seed: int = 7) -> tuple[float, float]:
    """min and max of 1 − ω₁ − ω₂ over random locally convex quadruples (turns in (0.05, π − 0.05))."""
    rng = np.random.default_rng(seed)
    lo, hi = 1.0, 0.0
    for _ in range(samples):
        t1, t2 = rng.uniform(0.05, math.pi - 0.05, 2)
        lengths, heading = rng.uniform(0.2, 5, 3), rng.uniform(0, 2 * math.pi)
        pts, d = [np.zeros(2)], heading
        for turn, length in zip((0.0, t1, t2), lengths):
            d += turn
            pts.append(pts[-1] + length * np.array([math.cos(d), math.sin(d)]))
        q = np.array(pts)
        out = subdivide(q, "lian4", 1, closed=False, keep_ends=False)
        e = q[2] - q[1]
        w1 = (out[2] - q[1]) @ e / (e @ e)
        w2 = (q[2] - out[3]) @ e / (e @ e)
        lo, hi = min(lo, 1 - w1 - w2), max(hi, 1 - w1 - w2)
    return lo, hi


def _diameter(points: ArrayLike) -> float:
    points = np.asarray(points, dtype=float)
    return float(np.max(np.hypot(*(points[:, None] - points[None]).reshape(-1, 2).T)))


def _outside_square(curve: np.ndarray) -> float:
    """How far a curve reaches past the square [-1, 1]², relative to its diagonal."""
    return float(max(0.0, np.max(np.abs(curve)) - 1.0) / _diameter(ex.SQUARE))


def _reach_beyond(curve: np.ndarray, polygon: np.ndarray) -> float:
    """How far a curve reaches past the edge lines of a convex counter-clockwise polygon, per diameter."""
    p, q = polygon, np.roll(polygon, -1, 0)
    edge = q - p
    outward = np.column_stack([edge[:, 1], -edge[:, 0]]) / np.hypot(*edge.T)[:, None]
    reach = np.einsum("ked,ed->ke", curve[:, None] - p[None], outward).max()
    return float(max(0.0, reach) / _diameter(polygon))


def _hausdorff(a: np.ndarray, b: np.ndarray) -> float:
    d = np.hypot(*(a[:, None] - b[None]).reshape(-1, 2).T).reshape(len(a), len(b))
    return float(max(d.min(0).max(), d.min(1).max()))


def _folds_on_a_line(w: float, name: str = "lian3") -> bool:
    """A scheme of tension ``w`` at level 1 on a straight edge between two edges a hundredth of its
    length: out of order?"""
    line = np.array([[-0.01, 0.0], [0.0, 0.0], [1.0, 0.0], [1.01, 0.0]])
    return bool(np.any(np.diff(subdivide(line, name, 1, closed=False, w=w)[:, 0]) < 0))


def _circle_samples(degrees: ArrayLike) -> np.ndarray:
    angles = np.radians(np.asarray(degrees, dtype=float))
    return np.column_stack([np.cos(angles), np.sin(angles)])


def _roundness(name: str, context: dict[str, Any]) -> str:
    values = {n: radial_deviation(c, *fit_circle(c)) for n in (3, 4, 6) for c in [subdivide(ex.regular(n), name, 6)]}
    return "radial deviation from the best-fitting circle after 6 levels: " + ", ".join(
        f"{n}-gon {_e(v)}" for n, v in values.items()
    )


def _overshoot(name: str, context: dict[str, Any]) -> str:
    reach = {n: _outside_square(subdivide(ex.SQUARE, n, 6)) for n in dict.fromkeys((name, "chaikin", "lian4"))}
    return "reach past the square's edges after 6 levels, per diagonal: " + ", ".join(
        f"{n} {_e(v)}" for n, v in reach.items()
    )


def _corner_gap(name: str, context: dict[str, Any]) -> str:
    side = 2.0  # of ex.SQUARE
    gap = {
        n: float(np.min(np.hypot(*(subdivide(ex.SQUARE, n, _levels(n, 6)) - ex.SQUARE[0]).T)) / side)
        for n in dict.fromkeys((name, "chaikin", "lian4"))
    }
    figures = ", ".join(f"{n} {v:.3f}" for n, v in gap.items())
    return f"distance of the curve from a square's corner, per side: {figures}"


def _curvature_jumps(name: str, context: dict[str, Any]) -> str:
    k = context["quad"][name].curvature_max
    return "largest curvature on the quadrilateral at levels 5–8: " + ", ".join(f"{v:.3f}" for v in k[-4:])


def _leaves_incircle(name: str, context: dict[str, Any]) -> str:
    regular, scalene = context["circle"][name][:2]
    return f"tangency after 6 levels: scalene triangle {_e(scalene)}, regular polygons {_e(regular)}"


def _reversal(name: str, context: dict[str, Any]) -> str:
    q = ex.QUADRILATERAL
    apart = {
        n: _hausdorff(subdivide(q, n, 6), subdivide(q[::-1], n, 6)) / _diameter(q)
        for n in dict.fromkeys((name, "lian4"))
    }
    figures = ", ".join(f"{n} {_e(v)}" for n, v in apart.items())
    what = "Hausdorff distance between the curves of the quadrilateral and of its reversal, 6 levels, per diameter"
    return f"{what}: {figures}"


def _folds(name: str, context: dict[str, Any]) -> str:
    folds = {w: _folds_on_a_line(w, name) for w in (0.24, 0.25, 0.26)}
    return "a straight edge between two of a hundredth its length, level 1, new points out of order: " + ", ".join(
        f"w = {w:g} {'yes' if f else 'no'}" for w, f in folds.items()
    )


def _not_settling(name: str, context: dict[str, Any]) -> str:
    return "measured on world-atlas 110m by the real-data tests (tests/test_real_data.py, `UNSETTLED`)"


def _circle_gaps(name: str, context: dict[str, Any]) -> str:
    gaps = {
        label: radial_deviation(subdivide(_circle_samples(degrees), name, 5), [0, 0], 1.0)
        for label, degrees in (("largest gap 160°", (0, 100, 200)), ("largest gap 240°", (0, 60, 120)))
    }
    return "radial deviation of three samples of the unit circle after 5 levels: " + ", ".join(
        f"{label} {_e(v)}" for label, v in gaps.items()
    )


def _not_incircle(name: str, context: dict[str, Any]) -> str:
    incircle, _, through = context["circle"][name][:3]
    return (
        f"after 6 levels on regular polygons: distance from the incircle {_e(incircle)}, from the circle through "
        f"the vertices {_e(through)}"
    )


def _hairpin(name: str, context: dict[str, Any]) -> str:
    curve = subdivide(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1e-9]]), name, 6)
    off = float(np.abs(curve[:, 1]).max()) if np.isfinite(curve).all() else math.inf
    return (
        "the needle (0, 0), (1, 0), (0, 1e-9), whose tip and base have opposite normals, after 6 levels: every "
        f"point finite, at most {_e(off)} off the x axis (the circle through its three points is huge)"
    )


def _off_circle(name: str, context: dict[str, Any]) -> str:
    samples = _circle_samples([0, 40, 100, 130, 200, 290])
    off = {n: radial_deviation(subdivide(samples, n, 6), [0, 0], 1.0) for n in dict.fromkeys((name, "circle_spline"))}
    return "six irregular samples of the unit circle, 6 levels, distance from it: " + ", ".join(
        f"{n} {_e(v)}" for n, v in off.items()
    )


def _beyond_edges(name: str, context: dict[str, Any]) -> str:
    beyond = {
        (label, n): _reach_beyond(subdivide(polygon, n, 8), polygon)
        for label, polygon in (("quadrilateral", ex.QUADRILATERAL), ("irregular hexagon", ex.IRREGULAR_HEXAGON))
        for n in dict.fromkeys((name, "lian4"))
    }
    return "reach past the edge lines of convex polygons after 8 levels, per diameter: " + "; ".join(
        f"{label}: {n} {_e(v)}" for (label, n), v in beyond.items()
    )


#: The measurement behind each kind of caveat, by the name a registry entry gives it
#: (``Caveat.evidence``): ``measure(scheme, context)`` is the text of its row in the findings.
EVIDENCE = {
    "roundness": _roundness,
    "overshoot": _overshoot,
    "corner_gap": _corner_gap,
    "curvature_jumps": _curvature_jumps,
    "leaves_incircle": _leaves_incircle,
    "reversal": _reversal,
    "folds": _folds,
    "not_settling": _not_settling,
    "circle_gaps": _circle_gaps,
    "not_incircle": _not_incircle,
    "hairpin": _hairpin,
    "off_circle": _off_circle,
    "beyond_edges": _beyond_edges,
}


def caveat_rows(circle: dict[str, Any], quad: dict[str, Any]) -> list[str]:
    """One row per registry caveat, with the measurement its entry names (``EVIDENCE``)."""
    context = {"circle": circle, "quad": quad}
    return [
        f"| {info['name']} | {caveat} | {EVIDENCE[evidence](info['name'], context)} |"
        for info in schemes()
        for caveat, evidence in zip(info["caveats"], info["evidence"])
    ]


#: The cubic B-spline (the circle-average schemes with linear averages, degree 3): vertex mask (1, 6, 1)/8.
CUBIC_BSPLINE = LinearScheme(2, [[(-1, 0.125), (0, 0.75), (1, 0.125)], [(0, 0.5), (1, 0.5)]], name="cubic B-spline")
#: The shapes of the comparison of lian4 and incircle_spline, with the gallery figure's labels.
CIRCLE_SPLINE_SHAPES = (
    ("quadrilateral", ex.QUADRILATERAL),
    ("scalene triangle", ex.SCALENE_TRIANGLE),
    ("non-convex pentagon", ex.NONCONVEX_PENTAGON),
)


def curvature_jump(curve: np.ndarray) -> float:
    """The largest change of the discrete curvature between neighbouring vertices of a closed curve."""
    k = curvature(curve)
    return float(np.abs(k - np.roll(k, 1)).max())


def incircle_spline_table() -> tuple[list[str], dict[tuple[str, str], Any]]:
    """lian4 against incircle_spline (and circle_spline) at levels 6, 8 and 10 on the three shapes:
    largest curvature, largest neighbour jump, the last jump ratio; how far apart the limit shapes are."""
    rows, figures = [], {}
    for label, polygon in CIRCLE_SPLINE_SHAPES:
        size = _diameter(polygon)
        fine = {n: subdivide(polygon, n, 10) for n in ("lian4", "incircle_spline", "circle_spline")}
        fine["cubic"] = CUBIC_BSPLINE.subdivide(polygon, 10)
        for name in ("lian4", "incircle_spline", "circle_spline"):
            curves = {level: subdivide(polygon, name, level) for level in (6, 8, 9, 10)}
            k = {level: float(np.abs(curvature(c)).max()) for level, c in curves.items()}
            jump = {level: curvature_jump(c) for level, c in curves.items()}
            figures[(label, name)] = (k, jump)
            apart = _hausdorff(fine[name][::8], fine["lian4"][::8]) / size
            cubic = _hausdorff(fine[name][::8], fine["cubic"][::8]) / size
            rows.append(
                f"| {label} | {name} | {k[6]:.4g}, {k[8]:.4g}, {k[10]:.4g} | {_e(abs(k[10] - k[9]) / k[10])} | "
                f"{_e(jump[6])}, {_e(jump[8])}, {_e(jump[10])} | {jump[10] / jump[9]:.3f} | "
                f"{'—' if name == 'lian4' else _e(apart)} | {_e(cubic)} |"
            )
    return rows, figures


def circle_average_circles() -> dict[str, Any]:
    """The circle errors of the circle-average schemes over 12 (incircle) and 10 (samples) levels."""
    rng = np.random.default_rng(11)
    tangential, samples = 0.0, 0.0
    for _ in range(20):
        angles = np.sort(rng.uniform(0, 2 * math.pi, rng.integers(3, 9)))
        if np.max(np.diff(np.append(angles, angles[0] + 2 * math.pi))) >= math.pi:
            continue  # the tangent lines of touch points more than a half turn apart do not meet on that side
        polygon = ex.tangential(angles)
        for m in (2, 3, 5):
            curve = subdivide(polygon, "incircle_spline", 12, degree=m)
            tangential = max(tangential, radial_deviation(curve, [0, 0], 1.0))
            points = np.column_stack([np.cos(angles), np.sin(angles)])
            samples = max(samples, radial_deviation(subdivide(points, "circle_spline", 10, degree=m), [0, 0], 1.0))
    arc = _circle_samples([10, 25, 70, 80, 130, 170])
    open_arc = max(
        radial_deviation(subdivide(arc, "circle_spline", 10, closed=False, keep_ends=k), [0, 0], 1.0)
        for k in (True, False)
    )
    return {"tangential": tangential, "samples": samples, "open arc": open_arc}


def winding_number(curve: np.ndarray, centre: ArrayLike) -> float:
    a = np.unwrap(np.arctan2(*(np.vstack([curve, curve[:1]]) - centre).T[::-1]))
    return float((a[-1] - a[0]) / (2 * math.pi))


def build() -> str:
    circle_rows, circle = circle_table()
    quad_rows, quad = smoothness_table(ex.QUADRILATERAL, "quadrilateral")
    tri_rows, _ = smoothness_table(ex.SCALENE_TRIANGLE, "triangle")
    lo, hi = theorem1_bounds()
    spline_rows, spline = incircle_spline_table()
    quad_tri = {n: spline[("scalene triangle", n)][0][10] for n in ("lian4", "incircle_spline")}
    averages = circle_average_circles()
    square6 = {
        n: radial_deviation(c, *fit_circle(c))
        for n in ("chaikin", "dlg4", "quintic", "quartic3")
        for c in [subdivide(ex.SQUARE, n, _levels(n, 6))]
    }
    iso = {n: radial_deviation(c, *fit_circle(c)) for n in ("ratbez", "nasri") for c in [subdivide(ISOSCELES, n, 5)]}
    sca = {
        n: radial_deviation(c, *fit_circle(c))
        for n in ("ratbez", "nasri")
        for c in [subdivide(ex.SCALENE_TRIANGLE, n, 5)]
    }
    kappa_diag = {
        k: float(np.max(subdivide(ex.SQUARE, "lian4", 5, kappa=k) @ np.array([1, 1]) / math.sqrt(2)))
        for k in (0.5, 0.9, 1.0, 1.1)
    }
    star_curve = subdivide(ex.IRREGULAR_STAR, "lian4", 6)
    winding = winding_number(star_curve, ex.IRREGULAR_STAR.mean(axis=0))
    t6 = subdivide(ex.T_SHAPE, "lian4", 6)
    merged = t6[np.any(t6 != np.roll(t6, 1, 0), axis=1)]  # a repeated vertex hides its corner in a zero-length edge
    t_corner = math.degrees(turning_angles(merged).max())
    ratbez_regular = max(
        tangency_error(subdivide(ex.regular(n), "ratbez", 6), [0, 0], math.cos(math.pi / n)) for n in REGULAR
    )
    cross_angles = [turning_angles(subdivide(ex.CROSS, "lian4", L)).max() for L in (5, 6)]
    # lian3: the fold, and the collinear rule against its limit.
    pent = subdivide(ex.regular(5), "lian3", 3)
    fold = bool(np.any(np.diff(np.unwrap(np.arctan2(pent[:, 1], pent[:, 0]))) < 0))
    lian3_w = {
        w: max(
            radial_deviation(subdivide(ex.regular(n, 2.0, 0.3) + [0.4, -0.7], "lian3", 6, w=w), [0.4, -0.7], 2.0)
            for n in range(3, 13)
        )
        for w in (0.2, 1 / 3)
    }
    bent = np.array([[-1, 0], [0, 0], [math.cos(1e-9), math.sin(1e-9)]])
    bend = subdivide(bent, "lian3", 1, closed=False, keep_ends=False)[2, 0]
    straight = subdivide([[-1, 0], [0, 0], [1, 0]], "lian3", 1, closed=False, keep_ends=False)[2, 0]
    lian3_w_default = make_scheme("lian3").params["w"]
    hexagon = subdivide(ex.regular(6), "lian3", 1)
    arc = np.arctan2(hexagon[1, 1], hexagon[1, 0]) / (2 * math.pi / 6)
    nasri_cut = subdivide(ex.SQUARE, "nasri", 1)
    lian4_k = quad["lian4"].curvature_max
    right_triangle = np.array([[0.0, 3.0], [0.0, 0.0], [1.0, 3.0]])
    right = subdivide(right_triangle, "sabin_dodgson", 1)
    right_gap = radial_deviation(right[3:4], *fit_circle(right_triangle))

    folded = (
        "A regular pentagon is already folded at level 3 (its points out of order along the circle)"
        if fold
        else "A regular pentagon does not fold by level 3"
    )
    lines = [
        "# Findings",
        "",
        f"Measured by `circlecut.analysis` (circlecut {__version__}); rerun with `make findings` "
        "(`circlecut findings docs/findings.md`). Shapes are those of `circlecut.paper.shapes`; where the paper "
        "gives no coordinates they are chosen there.",
        "",
        "## Circles",
        "",
        f"After {CIRCLE_LEVELS} levels ({CIRCLE_LEVELS - 2} for the ternary schemes): the largest relative "
        "distance of an edge line from the incircle (tangency) and of a vertex from the circumcircle (radial), "
        "over regular polygons with 3 to 8 sides and on the scalene triangle.",
        "",
        "| scheme | preserves | levels | tangency, regular | tangency, triangle | radial, regular | radial, triangle |",
        "|---|---|---|---|---|---|---|",
        *circle_rows,
        "",
        "## Smoothness and curvature",
        "",
        "`exponent`: decay of the 6th differences as a power of the arity, the Hölder-type regularity of "
        "the points as a sequence (2 for a quadratic B-spline, 5 for a quintic); the rates of the 1st, "
        "2nd, 3rd differences at the last level; the last ratio of the largest turning angle (½ per binary "
        "level on a C¹ limit); the largest discrete curvature at the last three levels and whether it "
        "settles. 8 levels (6 for the ternary schemes).",
        "",
        "Irregular quadrilateral (0, 0), (4, 0), (5, 3), (1, 4):",
        "",
        "| scheme | levels | exponent | rates Δ1 / Δ2 / Δ3 | angle decay | largest curvature | bounded |",
        "|---|---|---|---|---|---|---|",
        *quad_rows,
        "",
        "Scalene triangle (0, 0), (4, 0), (1, 3):",
        "",
        "| scheme | levels | exponent | rates Δ1 / Δ2 / Δ3 | angle decay | largest curvature | bounded |",
        "|---|---|---|---|---|---|---|",
        *tri_rows,
        "",
        "## lian4 against incircle_spline",
        "",
        "The circle-average schemes (docs/schemes.md §6, degree 3) beside lian4, whose circles incircle_spline "
        "shares: the largest discrete curvature at levels 6, 8 and 10 and its relative change from level 9 to "
        "10; the largest curvature jump between neighbouring points at levels 6, 8, 10 and its ratio from "
        "level 9 to 10 (½ is what a curvature-continuous limit gives); how far the limit shape (level 10) is "
        "from lian4's and from the cubic B-spline's, per diameter (Hausdorff distance). The gallery figure "
        "`lian4_vs_incircle_spline` draws the curvature against arc length and the three limit shapes.",
        "",
        "| shape | scheme | largest curvature | change 9→10 | largest jump | jump ratio | from lian4 | from cubic |",
        "|---|---|---|---|---|---|---|---|",
        *spline_rows,
        "",
        f"Circles: twenty random tangential polygons (3–8 sides), degrees 2, 3, 5, after 12 levels of "
        f"incircle_spline: every point at most {_e(averages['tangential'])} of the radius from the incircle; "
        f"their touch points as irregular samples of the circle, 10 levels of circle_spline: "
        f"{_e(averages['samples'])}; an open arc of six irregular samples, 10 levels, ends kept or not: "
        f"{_e(averages['open arc'])}.",
        "",
        "## The paper's claims beside the measurements",
        "",
        "| claim | where | measured |",
        "|---|---|---|",
        "| Linear schemes are not circular-invariant: the square does not become a circle | §1.1, Fig. 1, App. A | "
        "radial deviation from the best-fitting circle after 6 levels: "
        + ", ".join(f"{n} {_e(v)}" for n, v in square6.items())
        + " |",
        "| The rational-Bézier and Nasri schemes are not circular-invariant on isosceles and scalene triangles | "
        "§1.2–1.3, Fig. 5 | radial deviation from the best-fitting circle, 5 levels: isosceles "
        + ", ".join(f"{n} {_e(v)}" for n, v in iso.items())
        + "; scalene "
        + ", ".join(f"{n} {_e(v)}" for n, v in sca.items())
        + " |",
        "| The 3-point schemes are circular-invariant | §1.4, Fig. 7 | distance from the triangle's circumcircle "
        f"after 6 levels: lian3 {_e(circle['lian3'][3])}, lian3b {_e(circle['lian3b'][3])}; from the circle of "
        f"regular polygons: lian3 {_e(circle['lian3'][2])}, lian3b {_e(circle['lian3b'][2])} |",
        "| lian4 is circular-invariant: polygons with an incircle converge to it | §2, Figs. 10, 13 | tangency "
        f"after 6 levels: regular polygons {_e(circle['lian4'][0])}, scalene triangle {_e(circle['lian4'][1])} |",
        "| Theorem 1: 0 < 1 − ω₁ − ω₂ < ½ for locally convex data, hence convergence | §3, eq. (31) | "
        f"over 4000 random locally convex quadruples: {lo:.4f} ≤ 1 − ω₁ − ω₂ ≤ {hi:.4f} |",
        "| κ changes the radius; the curves are nested | §2, eq. (28), Fig. 11 | reach along the diagonal of the "
        "square after 5 levels: "
        + ", ".join(f"κ = {k:g}: {v:.4f}" for k, v in kappa_diag.items())
        + " (every curve through the edge midpoints) |",
        f"| An irregular star polygon gives a self-intersecting double loop | Fig. 10(c) | winding number of the "
        f"6-level curve about the centroid: {winding:.3f} |",
        f"| The repeated vertices of the T shape make sharp corners | Fig. 16(d) | largest turning angle after "
        f"6 levels, repeated points merged: {t_corner:.1f}° (a smooth curve's would be near 0) |",
        "| The adaptive rule handles non-convex data | §2, Figs. 15–16 | cross: largest turning angle at levels "
        f"5 and 6: {math.degrees(cross_angles[0]):.2f}°, {math.degrees(cross_angles[1]):.2f}° |",
        "",
        "## Caveats, measured",
        "",
        "Each caveat of the registry (`circlecut schemes`, `Scheme.info`, the editor) beside what shows it.",
        "",
        "| scheme | caveat | measured |",
        "|---|---|---|",
        *caveat_rows(circle, quad),
        "",
        "## What surprised us",
        "",
        f"1. **lian4 is circular but not curvature-continuous on general data.** On the irregular quadrilateral "
        f"its largest curvature grows by a near-constant step per level ({lian4_k[-4]:.3f}, {lian4_k[-3]:.3f}, "
        f"{lian4_k[-2]:.3f}, {lian4_k[-1]:.3f} at levels 5–8): spikes where the corners' circles meet "
        "(see the gallery's curvature picture). Its turning angles halve per level, so the limit is G¹. As a "
        f"sequence its points have regularity {quad['lian4'].exponent:.2f} only: the cut ratios differ from "
        "corner to corner, so the spacing never evens out.",
        f"2. **lian3 at the default w = 1/3 folds, even on regular polygons.** An edge between two much shorter "
        "ones gets its new points at √w of it from each end, so they cross when w ≥ ¼, and level 1 of lian3 "
        f"makes such edges: on a hexagon its new points sit at {arc:.3f} and {1 - arc:.3f} of each arc, not at the "
        f"thirds. {folded}; over regular polygons with "
        f"3–12 sides the distance from the circle after 6 levels is {_e(lian3_w[1 / 3])} with w = 1/3 and "
        f"{_e(lian3_w[0.2])} with w = 1/5.",
        f"3. **lian3's collinear rule was not the limit of its circle rule**, and now is (the contract's limit "
        f"form). For the triple (−1, 0), (0, 0), (1, 0) bent by 10⁻⁹ rad the left point is at x = {bend:.6f}; "
        f"exactly straight, at {straight:.6f}. The former rule ξ = η = 0 put it at A, x = {-lian3_w_default:g}, a jump "
        f"of {abs(straight + lian3_w_default):.3f} of the edge whenever a turn's sine crossed ε.",
        f"4. **Sabin–Dodgson's former guard s ≥ 1 only met s = 1.** Every circle through B and C has a radius of "
        "at least |BC|/2, so s ≤ 1 always; s = 1 exactly when BC is a diameter, i.e. at a right angle opposite "
        "the edge, and there the last bit of rounding picked the circle point or the 4-point rule, O(|BC|) "
        "apart. With s clamped to 1, the right triangle (0, 3), (0, 0), (1, 3) gives the edge from (0, 0) to "
        f"(1, 3) the point ({right[3, 0]:.4f}, {right[3, 1]:.4f}) on the circle through the triangle "
        f"(distance from it {_e(right_gap)}).",
        f"5. **Nasri's scheme as printed is asymmetric**: on the square its cuts are "
        f"{(1 - nasri_cut[0, 0]) / 2:.4f} and {(1 + nasri_cut[1, 0]) / 2:.4f} of an edge on the two sides of a corner, "
        "so it is not reversal symmetric.",
        f"6. **The nonlinear corner cutters' curvature grows too**: lian3b (w = 1/5) "
        f"{quad['lian3b'].curvature_max[-1]:.3g} and Sabin–Dodgson {quad['sabin_dodgson'].curvature_max[-1]:.3g} at "
        "level 8 on the quadrilateral, still rising; DLG's rises as its C¹-only limit predicts "
        f"({quad['dlg4'].curvature_max[-1]:.3g}).",
        f"7. **The rational-Bézier scheme keeps the incircle of regular polygons** (tangency "
        f"{_e(ratbez_regular)} after 6 levels, 3–8 sides): with equal turns its cut (1 − s)/2 = 1/(2(1 + cos θ/2)) "
        "is exactly lian4's. It fails only where the turns differ, as Fig. 5 shows on triangles.",
        f"8. **Carrying normals makes lian4's circles curvature continuous.** incircle_spline starts from the "
        "very points where lian4's corner circles touch the edges, yet on the quadrilateral its largest "
        f"curvature is {quad['incircle_spline'].curvature_max[-1]:.4g} at level 8 against lian4's "
        f"{lian4_k[-1]:.4g}: lian4's spikes are where one corner's circle hands over to the next with a jump "
        "in radius, and the circle averages blend the radii instead. On the scalene triangle "
        "incircle_spline's points lie on the incircle, so its three-point curvature is 1/r throughout (the "
        "jumps in the table are rounding, growing ×4 a level as the spacing halves); lian4's points are the "
        "vertices of polygons whose edges touch the incircle to 1e-15 but are cut unevenly, and their "
        f"three-point curvature stays {quad_tri['lian4']:.4g} against 1/r = {quad_tri['incircle_spline']:.4g}"
        ", with jumps of 0.1 at every level.",
        "",
    ]
    return "\n".join(lines)


def write_findings(path: str) -> str:
    text = build()
    write_atomic(path, text)
    return path
