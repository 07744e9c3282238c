"""The gallery: every figure of the seed paper redrawn by circlecut, as SVG and PNG, with an index page.
Needs matplotlib (``pip install circlecut[plot]``).

Each figure is data (``FIGURES``): panels of a shape, a scheme and the levels to draw, so that the
figures, their captions and the tests all read the same list.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from html import escape
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..analysis import arc_length, curvature, curvature_comb, incircle
from ..errors import MissingDependencyError
from ..formats.files import write_atomic
from ..subdivision import scheme as make_scheme
from . import shapes as ex


@dataclass(frozen=True)
class Panel:
    title: str
    points: np.ndarray
    scheme: str
    levels: tuple[int, ...]
    closed: bool = True
    params: dict[str, float] = field(default_factory=dict)
    mark_level: int | None = None  # draw the vertices of this level
    incircle: bool = True


@dataclass(frozen=True)
class Figure:
    name: str
    caption: str
    panels: tuple[Panel, ...]
    columns: int = 2


def _p(title: str, points: ArrayLike, scheme: str, *levels: int, **kw: Any) -> Panel:
    return Panel(title, np.asarray(points, dtype=float), scheme, tuple(levels), **kw)


T, Q = ex.SCALENE_TRIANGLE, ex.QUADRILATERAL
FIGURES: tuple[Figure, ...] = (
    Figure(
        "fig01",
        "Fig. 1: a square after 6 levels of the four linear schemes: (a) Chaikin, (b) DLG 4-point, "
        "(c) quintic B-spline N6, (d) ternary quartic B-spline N5. Round-looking, none of them a circle.",
        (
            _p("(a) chaikin", ex.SQUARE, "chaikin", 6),
            _p("(b) dlg4", ex.SQUARE, "dlg4", 6),
            _p("(c) quintic", ex.SQUARE, "quintic", 6),
            _p("(d) quartic3", ex.SQUARE, "quartic3", 6),
        ),
    ),
    Figure(
        "fig05",
        "Fig. 5: a scalene triangle after 1 and 5 levels of the rational-Bézier scheme (16)-(18) "
        "(a, b) and of Nasri's biarc scheme as printed (19)-(21) (c, d); neither ends on a circle. "
        "The triangle's coordinates are chosen here (the paper gives none).",
        (
            _p("(a) ratbez, 1 level", T, "ratbez", 1),
            _p("(b) ratbez, 5 levels", T, "ratbez", 5),
            _p("(c) nasri, 1 level", T, "nasri", 1),
            _p("(d) nasri, 5 levels", T, "nasri", 5),
        ),
    ),
    Figure(
        "fig07",
        "Fig. 7: the same triangle under the 3-point circular-invariant schemes of Lian, Wang and "
        "Yang: ternary interpolating (22) after 1 and 5 levels (a, b), binary corner cutting (23) (c, d). "
        "Both stay on the triangle's circumcircle.",
        (
            _p("(a) lian3, 1 level", T, "lian3", 1),
            _p("(b) lian3, 5 levels", T, "lian3", 5),
            _p("(c) lian3b, 1 level", T, "lian3b", 1),
            _p("(d) lian3b, 5 levels", T, "lian3b", 5),
        ),
    ),
    Figure(
        "fig10",
        "Fig. 10: lian4 on (a) an irregular pentagon with an incircle, (b) the regular star polygon "
        "{5/2}, which ends on its incircle, and (c) an irregular star polygon, which gives a self-intersecting "
        "double loop (6 levels; the pentagon's and the irregular star's coordinates are chosen here).",
        (
            _p("(a) tangential pentagon", ex.TANGENTIAL_PENTAGON, "lian4", 6),
            _p("(b) star {5/2}", ex.STAR, "lian4", 6),
            _p("(c) irregular star", ex.IRREGULAR_STAR, "lian4", 6),
        ),
        columns=3,
    ),
    Figure(
        "fig11",
        "Fig. 11: the radius factor κ of (28) on a square, 5 levels, κ = 0.5, 0.9, 1, 1.1 from inside "
        "out: nested curves through the edge midpoints (κ read as in docs/schemes.md §3: the scaled circle stays "
        "tangent at the same foot point).",
        tuple(_p(f"κ = {k:g}", ex.SQUARE, "lian4", 5, params={"kappa": k}) for k in (0.5, 0.9, 1.0, 1.1)),
        columns=1,
    ),
    Figure(
        "fig12",
        "Fig. 12: the adaptive scheme on (a) a one-point impulse and (b) a two-point impulse, 6 levels "
        "(open polylines; the straight runs take Chaikin's rule).",
        (
            _p("(a) one-point impulse", ex.IMPULSE_ONE, "lian4", 6, closed=False),
            _p("(b) two-point impulse", ex.IMPULSE_TWO, "lian4", 6, closed=False),
        ),
    ),
    Figure(
        "fig13",
        "Fig. 13: lian4 on (a) the scalene triangle after 1 and (b) 5 levels, and on (c) an equilateral "
        "triangle, (d) a square, (e) a regular pentagon and (f) a regular hexagon, 5 levels with the level-2 "
        "vertices marked; every curve ends on the incircle (dashed).",
        (
            _p("(a) 1 level", T, "lian4", 1),
            _p("(b) 5 levels", T, "lian4", 5),
            _p("(c) equilateral", ex.EQUILATERAL_TRIANGLE, "lian4", 5, mark_level=2),
            _p("(d) square", ex.SQUARE, "lian4", 5, mark_level=2),
            _p("(e) pentagon", ex.REGULAR_PENTAGON, "lian4", 5, mark_level=2),
            _p("(f) hexagon", ex.REGULAR_HEXAGON, "lian4", 5, mark_level=2),
        ),
        columns=3,
    ),
    Figure(
        "fig14",
        "Fig. 14: lian4 on (a) an irregular quadrilateral and (b) an irregular hexagon, 6 levels "
        "(coordinates chosen here; neither has an incircle).",
        (_p("(a) quadrilateral", Q, "lian4", 6), _p("(b) hexagon", ex.IRREGULAR_HEXAGON, "lian4", 6)),
    ),
    Figure(
        "fig15",
        "Fig. 15: the adaptive scheme on (a) a non-convex pentagon after 1 and (b) 6 levels, and on "
        "(c, d) two cross-shaped polygons after 6 levels (coordinates chosen here).",
        (
            _p("(a) 1 level", ex.NONCONVEX_PENTAGON, "lian4", 1),
            _p("(b) 6 levels", ex.NONCONVEX_PENTAGON, "lian4", 6),
            _p("(c) cross", ex.CROSS, "lian4", 6),
            _p("(d) thin cross", ex.CROSS_THIN, "lian4", 6),
        ),
    ),
    Figure(
        "fig16",
        "Fig. 16: the adaptive scheme on (a, b) a non-convex polygon with four corners after 1 and 6 "
        "levels, and (c, d) the T shape whose vertices (−4, 0), (−1, 0), (1, 0), (4, 0) are repeated: its four "
        "sharp corners come from the repeated vertices.",
        (
            _p("(a) dart, 1 level", ex.DART, "lian4", 1),
            _p("(b) dart, 6 levels", ex.DART, "lian4", 6),
            _p("(c) T shape, 1 level", ex.T_SHAPE, "lian4", 1),
            _p("(d) T shape, 6 levels", ex.T_SHAPE, "lian4", 6),
        ),
    ),
    Figure(
        "fig17",
        "Fig. 17: an open spiral under lian4: (a) the data, (b) 1 level, (c) 4 levels, (d) the data "
        "with 1 and 5 levels (coordinates chosen here).",
        (
            _p("(a) data", ex.SPIRAL_OPEN, "lian4", closed=False),
            _p("(b) 1 level", ex.SPIRAL_OPEN, "lian4", 1, closed=False),
            _p("(c) 4 levels", ex.SPIRAL_OPEN, "lian4", 4, closed=False),
            _p("(d) 1 and 5 levels", ex.SPIRAL_OPEN, "lian4", 1, 5, closed=False),
        ),
    ),
    Figure(
        "lian4_vs_sabin_dodgson",
        "Beyond the paper: lian4 (keeps the incircle) beside Sabin–Dodgson's "
        "circle-preserving 4-point scheme (keeps the circumcircle), 6 levels each, incircles dashed.",
        tuple(
            _p(f"{name}: {scheme}", pts, scheme, 6, closed=closed)
            for name, pts, closed in (
                ("triangle", T, True),
                ("pentagon", ex.TANGENTIAL_PENTAGON, True),
                ("quadrilateral", Q, True),
                ("T shape", ex.T_SHAPE, True),
                ("spiral", ex.SPIRAL_OPEN, False),
            )
            for scheme in ("lian4", "sabin_dodgson")
        ),
        columns=4,
    ),
)


def _pyplot() -> Any:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise MissingDependencyError("the gallery needs matplotlib: pip install 'circlecut[plot]'") from None
    return plt


def _draw_panel(ax: Any, panel: Panel) -> None:
    ax.set_title(panel.title, fontsize=9)
    ax.set_aspect("equal")
    ax.axis("off")
    chosen = make_scheme(panel.scheme, **panel.params)
    pts = panel.points
    ring = np.vstack([pts, pts[:1]]) if panel.closed else pts
    ax.plot(*ring.T, color="#999999", lw=0.8, ls="--", marker="o", ms=2.5)
    circle = incircle(pts) if panel.closed and panel.incircle else None
    if circle is not None:
        centre, r = circle
        ax.add_patch(_circle_patch(centre, r))
    for i, level in enumerate(panel.levels):
        curve = chosen.subdivide(pts, level, panel.closed)
        loop = np.vstack([curve, curve[:1]]) if panel.closed else curve
        ax.plot(*loop.T, color=("#1f5fbf", "#c0392b", "#2e8b57")[i % 3], lw=1.2)
    if panel.mark_level is not None:
        marks = chosen.subdivide(pts, panel.mark_level, panel.closed)
        ax.plot(*marks.T, "o", color="#c0392b", ms=2.5)


def _circle_patch(centre: np.ndarray, r: float) -> Any:
    from matplotlib.patches import Circle

    return Circle((float(centre[0]), float(centre[1])), r, fill=False, ls=":", lw=1.0, color="#d33")


def _save(fig: Any, outdir: str, name: str) -> list[str]:
    import io

    paths = []
    for ext in ("svg", "png"):
        buffer = io.BytesIO()
        fig.savefig(buffer, format=ext, dpi=110, bbox_inches="tight")
        path = os.path.join(outdir, f"{name}.{ext}")
        _write_bytes_atomic(path, buffer.getvalue())
        paths.append(path)
    return paths


def _finish(fig: Any, outdir: str, name: str) -> list[str]:
    """Lays the figure out, saves it as SVG and PNG, and closes it."""
    fig.tight_layout()
    paths = _save(fig, outdir, name)
    _pyplot().close(fig)
    return paths


def _write_bytes_atomic(path: str, data: bytes) -> None:
    tmp = f"{path}.tmp-{os.getpid()}"
    with open(tmp, "wb") as handle:
        handle.write(data)
    os.replace(tmp, path)


def draw_figure(figure: Figure, outdir: str) -> list[str]:
    plt = _pyplot()
    rows = -(-len(figure.panels) // figure.columns)
    if figure.name == "fig11":  # one panel, every κ on it
        fig, ax = plt.subplots(figsize=(4.2, 4.2))
        ax.set_aspect("equal")
        ax.axis("off")
        square = ex.SQUARE
        ax.plot(*np.vstack([square, square[:1]]).T, color="#999999", lw=0.8, ls="--")
        for panel, colour in zip(figure.panels, ("#2e8b57", "#1f5fbf", "#000000", "#c0392b")):
            curve = make_scheme("lian4", **panel.params).subdivide(square, 5)
            ax.plot(*np.vstack([curve, curve[:1]]).T, color=colour, lw=1.0, label=panel.title)
        ax.legend(fontsize=8, loc="center")
    else:
        fig, axes = plt.subplots(rows, figure.columns, figsize=(3.2 * figure.columns, 3.2 * rows), squeeze=False)
        for ax in axes.flat[len(figure.panels) :]:
            ax.axis("off")
        for ax, panel in zip(axes.flat, figure.panels):
            _draw_panel(ax, panel)
    return _finish(fig, outdir, figure.name)


CURVATURE_SCHEMES = ("lian4", "chaikin", "quintic")
CURVATURE_LEVELS = (3, 5, 7)


def draw_curvature(outdir: str) -> list[str]:
    """Curvature against arc length, and the comb, for lian4, chaikin and quintic on the irregular
    quadrilateral at several levels."""
    plt = _pyplot()
    fig, axes = plt.subplots(2, len(CURVATURE_SCHEMES), figsize=(4.2 * len(CURVATURE_SCHEMES), 7.5))
    for column, name in enumerate(CURVATURE_SCHEMES):
        top, bottom = axes[0, column], axes[1, column]
        for level, colour in zip(CURVATURE_LEVELS, ("#bbbbbb", "#6a8fc7", "#1f2f5f")):
            curve = make_scheme(name).subdivide(Q, level)
            s = arc_length(curve)
            top.plot(s / s[-1], curvature(curve), color=colour, lw=1.0, label=f"level {level}")
        top.set_title(f"{name}: curvature against arc length", fontsize=9)
        top.set_xlabel("arc length (fraction)", fontsize=8)
        top.legend(fontsize=7)
        curve = make_scheme(name).subdivide(Q, CURVATURE_LEVELS[-1])
        bases, tips = curvature_comb(curve, scale=0.8)
        step = max(1, len(bases) // 160)
        for b, t in zip(bases[::step], tips[::step]):
            bottom.plot([b[0], t[0]], [b[1], t[1]], color="#c0392b", lw=0.5)
        bottom.plot(*tips[::step].T, color="#c0392b", lw=0.6)
        bottom.plot(*np.vstack([curve, curve[:1]]).T, color="#1f2f5f", lw=1.0)
        bottom.plot(*np.vstack([Q, Q[:1]]).T, color="#999999", lw=0.8, ls="--")
        bottom.set_aspect("equal")
        bottom.axis("off")
        bottom.set_title(f"{name}: curvature comb, level {CURVATURE_LEVELS[-1]}", fontsize=9)
    return _finish(fig, outdir, "curvature")


CURVATURE_CAPTION = (
    "Curvature of lian4, chaikin and quintic on an irregular quadrilateral (coordinates chosen "
    "here) against arc length at levels 3, 5 and 7, and their curvature combs. Chaikin's "
    "curvature is piecewise constant with jumps (a quadratic B-spline is only C1); the quintic "
    "one is smooth; lian4's follows the corners' circles."
)


SPLINE_LEVELS = (6, 8)


def draw_lian4_vs_incircle_spline(outdir: str) -> list[str]:
    """Per shape (the quadrilateral, the scalene triangle, a non-convex pentagon): the curvature of lian4
    and of incircle_spline against arc length at levels 6 and 8, and the limit shapes of lian4,
    incircle_spline and the cubic B-spline overlaid."""
    from .findings import CIRCLE_SPLINE_SHAPES, CUBIC_BSPLINE

    plt = _pyplot()
    fig, axes = plt.subplots(len(CIRCLE_SPLINE_SHAPES), 3, figsize=(12.6, 3.6 * len(CIRCLE_SPLINE_SHAPES)))
    for row, (label, polygon) in enumerate(CIRCLE_SPLINE_SHAPES):
        for column, name in enumerate(("lian4", "incircle_spline")):
            ax = axes[row, column]
            for level, colour in zip(SPLINE_LEVELS, ("#6a8fc7", "#1f2f5f")):
                curve = make_scheme(name).subdivide(polygon, level)
                s = arc_length(curve)
                ax.plot(s / s[-1], curvature(curve), color=colour, lw=0.9, label=f"level {level}")
            ax.set_title(f"{label}: {name}, curvature against arc length", fontsize=9)
            ax.set_xlabel("arc length (fraction)", fontsize=8)
            ax.legend(fontsize=7)
        # One vertical scale per row, so that the two schemes' spikes compare at a glance.
        top = max(axes[row, 0].get_ylim()[1], axes[row, 1].get_ylim()[1])
        bottom = min(axes[row, 0].get_ylim()[0], axes[row, 1].get_ylim()[0])
        for ax in axes[row, :2]:
            ax.set_ylim(bottom, top)
        ax = axes[row, 2]
        ax.plot(*np.vstack([polygon, polygon[:1]]).T, color="#999999", lw=0.8, ls="--", marker="o", ms=2.5)
        circle = incircle(polygon)
        if circle is not None:
            ax.add_patch(_circle_patch(*circle))
        shapes = (
            ("lian4", make_scheme("lian4").subdivide(polygon, 8), "#c0392b", "-"),
            ("incircle_spline", make_scheme("incircle_spline").subdivide(polygon, 8), "#1f2f5f", "-"),
            ("cubic B-spline", CUBIC_BSPLINE.subdivide(polygon, 8), "#2e8b57", "--"),
        )
        for name, curve, colour, style in shapes:
            ax.plot(*np.vstack([curve, curve[:1]]).T, color=colour, lw=1.0, ls=style, label=name)
        ax.set_aspect("equal")
        ax.axis("off")
        ax.legend(fontsize=7, loc="upper right")
        ax.set_title(f"{label}: limit shapes (level 8)", fontsize=9)
    return _finish(fig, outdir, "lian4_vs_incircle_spline")


SPLINE_CAPTION = (
    "lian4 against incircle_spline (degree 3) on the irregular quadrilateral, the scalene triangle and a "
    "non-convex pentagon: curvature against arc length at levels 6 and 8 (one scale per row), and the limit "
    "shapes of lian4, incircle_spline and the cubic B-spline over the control polygon and, where it has one, "
    "its incircle (dotted). lian4's curvature spikes where one corner's circle meets the next and grows with "
    "the level; incircle_spline's is continuous and the same at both levels. Numbers: docs/findings.md."
)


def write_gallery(outdir: str, editor: str | None = None, home: str | None = None) -> list[str]:
    """Draws every figure into ``outdir`` (SVG and PNG) and writes ``index.html``, linked to the
    curve editor at ``editor`` and to the demo's page at ``home`` when given; returns the paths."""
    os.makedirs(outdir, exist_ok=True)
    written, items = [], []
    for figure in FIGURES:
        written += draw_figure(figure, outdir)
        items.append((figure.name, figure.caption))
    written += draw_curvature(outdir)
    items.append(("curvature", CURVATURE_CAPTION))
    written += draw_lian4_vs_incircle_spline(outdir)
    items.append(("lian4_vs_incircle_spline", SPLINE_CAPTION))
    body = "\n".join(
        f'<figure id="{name}"><img src="{name}.svg" alt="{escape(name)}">'
        f'<figcaption>{escape(caption)} <a href="{name}.png">PNG</a></figcaption></figure>'
        for name, caption in items
    )
    links = [(text, href) for text, href in (("The demo", home), ("Open the curve editor", editor)) if href]
    anchors = " · ".join(f'<a href="{escape(href)}">{text}</a>' for text, href in links)
    link = f"<nav><p>{anchors}</p></nav>" if links else ""
    index = os.path.join(outdir, "index.html")
    write_atomic(
        index,
        f"""<!doctype html>
<html lang="en"><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>circlecut gallery</title>
<style>body{{font-family:sans-serif;max-width:960px;margin:auto;padding:1em}}img{{max-width:100%}}
figure{{margin:2em 0}}figcaption{{font-size:0.95em;color:#333}}</style>
<h1>circlecut gallery</h1>
<p>Every figure of J.-A. Lian, <i>A New Four Point Circular-Invariant Corner-Cutting Subdivision for Curve
Design</i> (2012), redrawn by circlecut; dashed grey: the control polygon, dotted red: its incircle.</p>
{link}
{body}
</html>
""",
    )
    return written + [index]
