"""The main job of ``make demo``: the bundled shapes smoothed by lian4 beside the classic schemes,
as SVG drawings with an index page."""

from __future__ import annotations

import os
from html import escape

from ..analysis import incircle
from ..api import subdivide
from ..formats.files import write_atomic
from ..schemes import scheme
from .drawing import Layer, Panel, figure
from .shapes import SHAPES

#: Schemes drawn for every shape, with the levels that give comparable point counts.
DEMO_SCHEMES = [("lian4", 5), ("chaikin", 5), ("dlg4", 5), ("quintic", 5), ("quartic3", 3), ("sabin_dodgson", 5)]


def write_demo(outdir: str) -> list[str]:
    """Writes one SVG per shape and ``index.html`` into ``outdir``; returns the paths written."""
    os.makedirs(outdir, exist_ok=True)
    written = []
    for shape, (points, closed) in SHAPES.items():
        circle = incircle(points) if closed else None
        panels = []
        for name, levels in DEMO_SCHEMES:
            curve = subdivide(points, name, levels, closed=closed)
            panels.append(
                Panel(
                    f"{name}, {levels} levels",
                    [
                        Layer(points, closed, stroke="#999", width=1.0, dash="3 3", dots=True),
                        Layer(curve, closed, stroke="#1f5fbf" if name == "lian4" else "#2a2a2a"),
                    ],
                    [circle] if circle else [],
                )
            )
        path = os.path.join(outdir, f"{shape}.svg")
        write_atomic(path, figure(panels, columns=3, title=shape.replace("_", " ")))
        written.append(path)
    items = "\n".join(
        f'<figure><img src="{escape(os.path.basename(p))}" alt="{escape(os.path.basename(p))}">'
        f"<figcaption>{escape(os.path.basename(p)[:-4].replace('_', ' '))}</figcaption></figure>"
        for p in written
    )
    summary = escape(scheme("lian4").info()["name"])
    index = os.path.join(outdir, "index.html")
    write_atomic(
        index,
        f"""<!doctype html>
<html lang="en"><meta charset="utf-8"><title>circlecut demo</title>
<style>body{{font-family:sans-serif;max-width:900px;margin:auto}}img{{max-width:100%}}</style>
<h1>circlecut demo</h1>
<p>Each shape smoothed by {summary} (blue) and by the classic schemes (black). The dashed red circle is
the control polygon's incircle where it has one: {summary} keeps every edge of every level tangent to it.</p>
{items}
</html>
""",
    )
    return written + [index]
