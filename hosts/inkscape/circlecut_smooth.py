#!/usr/bin/env python3
"""Extensions → Modify Path → Smooth (circlecut): every selected path (every path when nothing is
selected) smoothed by a circlecut scheme, in document units. Each subpath's nodes are the control
polygon; a subpath closed with Z is a closed curve. Style, id and every other attribute stay as they
were. With arcs, the limit curve is written as SVG arcs within the tolerance.

Inkscape runs this with its own Python, which needs the circlecut package:
``python3 -m pip install --user circlecut`` (today: the wheel from ``make package``)."""

from __future__ import annotations

import math
import sys

import inkex
from inkex.paths import Move, ZoneClose
from lxml import etree

try:
    import numpy as np

    import circlecut
except ImportError as missing:  # shown by Inkscape in its message box
    sys.stderr.write(
        f"Smooth (circlecut) needs the circlecut package for Inkscape's Python ({missing.name} is missing): "
        "python3 -m pip install --user circlecut\n"
    )
    sys.exit(1)


def subpaths(path: inkex.Path) -> list[tuple[list[inkex.Vector2d], bool]]:
    """Each subpath's nodes (end points) and whether it closes; a closing node equal to the first
    counts once."""
    found: list[tuple[list[inkex.Vector2d], bool]] = []
    first = prev = inkex.Vector2d()
    for segment in path.to_absolute():
        end = segment.end_point(first, prev)
        if isinstance(segment, Move):
            found.append(([end], False))
            first = end
        elif isinstance(segment, ZoneClose):
            nodes, _ = found[-1]
            if len(nodes) > 1 and nodes[-1] == nodes[0]:
                nodes.pop()
            found[-1] = (nodes, True)
        else:
            found[-1][0].append(end)
        prev = end
    return [(nodes, closed) for nodes, closed in found if len(nodes) >= 2]


def to_document(element: inkex.BaseElement) -> inkex.Transform:
    """The element's transform to document units, read from the attributes without writing them
    back (inkex's own ``composed_transform`` rewrites each ancestor's transform to 6 digits)."""
    chain = [element, *element.ancestors()]
    composed = inkex.Transform()
    for node in reversed(chain):
        composed = composed @ inkex.Transform(etree.ElementBase.get(node, "transform"))
    return composed


def number(value: float) -> str:
    """The shortest text that reads back to the same float64."""
    return repr(float(value)) if value != int(value) or abs(value) >= 1e15 else str(int(value))


def similarity(transform: inkex.Transform) -> tuple[float, bool] | None:
    """The scale of a transform without skew or uneven scale, and whether it mirrors; None otherwise."""
    a, b, c, d = transform.a, transform.b, transform.c, transform.d
    scale = math.hypot(a, b)
    if scale == 0 or not math.isclose(math.hypot(c, d), scale, rel_tol=1e-9) or abs(a * c + b * d) > 1e-9 * scale**2:
        return None
    return scale, a * d - b * c < 0


class Smooth(inkex.EffectExtension):
    def add_arguments(self, pars):
        pars.add_argument("--scheme", default="lian4", help="a circlecut scheme (circlecut schemes lists them)")
        pars.add_argument("--levels", type=int, default=4, help="levels of subdivision")
        pars.add_argument("--tolerance", type=float, default=0.0, help="within this of the limit curve (0: levels)")
        pars.add_argument("--keep_corners", type=float, default=0.0, help="corners of this many degrees stay (0: none)")
        pars.add_argument("--arcs", type=inkex.Boolean, default=False, help="write arcs (needs a tolerance)")

    def settings(self) -> dict:
        o = self.options
        chosen: dict = {"tolerance": o.tolerance} if o.tolerance > 0 else {"levels": o.levels}
        if o.keep_corners > 0:
            chosen["keep_corners"] = o.keep_corners
        return chosen

    def effect(self):
        if self.options.arcs and self.options.tolerance <= 0:
            raise inkex.AbortExtension("Arcs need a tolerance: the distance they may keep from the limit curve.")
        elements = self.svg.selection.filter(inkex.PathElement) or self.svg.descendants().filter(inkex.PathElement)
        for element in elements:
            try:
                self.smooth(element)
            except circlecut.InputError as error:
                raise inkex.AbortExtension(f"{element.get_id()}: {error}") from None

    def smooth(self, element: inkex.PathElement) -> None:
        forward = to_document(element)
        back = -forward
        found = subpaths(element.path)
        if not found:
            return
        curves = [np.array([tuple(forward.apply_to_point(p)) for p in nodes]) for nodes, _ in found]
        closed = [c for _, c in found]
        scheme = circlecut.scheme(self.options.scheme)
        parts = []
        if self.options.arcs:
            shape = similarity(back)
            if shape is None:
                raise inkex.AbortExtension(f"{element.get_id()}: arcs need a transform without skew or uneven scale")
            for points, is_closed in zip(curves, closed):
                spline = scheme.arcs(points, self.options.tolerance, is_closed, **self.settings_without_tolerance())
                parts.append(self.arc_path(spline, back, *shape))
        else:
            coords, offsets = circlecut.subdivide_many(curves, None, scheme, closed=closed, **self.settings())
            for k, is_closed in enumerate(closed):
                local = [back.apply_to_point(tuple(p)) for p in coords[offsets[k] : offsets[k + 1]]]
                text = " L ".join(f"{number(p.x)},{number(p.y)}" for p in local)
                parts.append(f"M {text}" + (" Z" if is_closed else ""))
        element.set("d", " ".join(parts))

    def settings_without_tolerance(self) -> dict:
        return {k: v for k, v in self.settings().items() if k not in ("tolerance", "levels")}

    @staticmethod
    def arc_path(spline, back: inkex.Transform, scale: float, mirrored: bool) -> str:
        point = lambda p: back.apply_to_point(tuple(p))  # noqa: E731
        start = point(spline.starts[0])
        out = [f"M {number(start.x)},{number(start.y)}"]
        for k in range(len(spline)):
            end = point(spline.starts[0] if spline.closed and k == len(spline) - 1 else spline.ends[k])
            if spline.is_arc[k]:
                radius = number(spline.radii[k] * scale)
                sweep = spline.sweeps[k]
                large = int(abs(sweep) > math.pi)
                positive = (sweep > 0) != mirrored
                out.append(f"A {radius} {radius} 0 {large} {int(positive)} {number(end.x)},{number(end.y)}")
            else:
                out.append(f"L {number(end.x)},{number(end.y)}")
        return " ".join(out) + (" Z" if spline.closed else "")


if __name__ == "__main__":
    Smooth().run()
