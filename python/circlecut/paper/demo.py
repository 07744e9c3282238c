"""The main job of ``make demo``: the bundled shapes smoothed by lian4 and the circle splines beside
the classic schemes, as SVG drawings, with the paper's figures redrawn (the gallery, when matplotlib
is there), the findings, and an index page that links them all."""

from __future__ import annotations

import os
from html import escape

from ..analysis import incircle
from ..api import subdivide
from ..errors import MissingDependencyError
from ..formats.files import write_atomic
from .drawing import Layer, Panel, figure
from .shapes import SHAPES

#: Schemes drawn for every shape, with the levels that give comparable point counts: Lian's scheme
#: and the two circle splines first (blue), then the classic and the circle-preserving ones.
DEMO_SCHEMES = [
    ("lian4", 5),
    ("incircle_spline", 5),
    ("circle_spline", 5),
    ("sabin_dodgson", 5),
    ("chaikin", 5),
    ("dlg4", 5),
    ("quintic", 5),
    ("quartic3", 3),
]
HIGHLIGHTED = ("lian4", "incircle_spline", "circle_spline")


def _from_subfolder(address: str) -> str:
    """``address`` (relative to the demo's folder, or absolute) as seen from a folder inside it."""
    if "://" in address or os.path.isabs(address):
        return address
    return "../" + address


def write_demo(outdir: str, editor: str | None = None, gallery: bool = True, findings: bool = True) -> list[str]:
    """Writes one SVG per shape, the gallery (``gallery/``, needs matplotlib: left out with a note
    when it is missing), the findings (``findings.md``) and ``index.html`` into ``outdir``; ``editor``
    is the curve editor's address relative to ``outdir``. Returns the paths written, the index last."""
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
                        Layer(curve, closed, stroke="#1f5fbf" if name in HIGHLIGHTED else "#2a2a2a"),
                    ],
                    [circle] if circle else [],
                )
            )
        path = os.path.join(outdir, f"{shape}.svg")
        write_atomic(path, figure(panels, columns=4, title=shape.replace("_", " ")))
        written.append(path)
    shapes = list(written)
    links = []
    if gallery:
        from .gallery import write_gallery

        try:
            folder = os.path.join(outdir, "gallery")
            written += write_gallery(folder, editor=_from_subfolder(editor) if editor else None, home="../index.html")
            links.append(("The paper's figures, redrawn", "gallery/index.html"))
        except MissingDependencyError as error:
            links.append((f"The paper's figures: {error}", ""))
    if findings:
        from .findings import write_findings

        written.append(write_findings(os.path.join(outdir, "findings.md")))
        links.append(("What we measured of every scheme (findings.md)", "findings.md"))
    if editor:
        links.append(("The curve editor", editor))
    nav = " · ".join(f'<a href="{escape(href)}">{escape(text)}</a>' if href else escape(text) for text, href in links)
    items = "\n".join(
        f'<figure><img src="{escape(os.path.basename(p))}" alt="{escape(os.path.basename(p))}">'
        f"<figcaption>{escape(os.path.basename(p)[:-4].replace('_', ' '))}</figcaption></figure>"
        for p in shapes
    )
    index = os.path.join(outdir, "index.html")
    write_atomic(
        index,
        f"""<!doctype html>
<html lang="en"><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>circlecut demo</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:auto;padding:1em}}img{{max-width:100%}}</style>
<h1>circlecut demo</h1>
<nav><p>{nav}</p></nav>
<p>Each shape smoothed by lian4, Lian's circular-invariant corner cutting, and by the two circle splines
(blue: incircle_spline keeps lian4's circles with a curvature-continuous limit, circle_spline keeps the
circle through the points), beside Sabin–Dodgson's circle-preserving scheme and the classic linear
schemes (black). The dashed red circle is the control polygon's incircle where it has one: lian4 keeps
every edge of every level tangent to it.</p>
{items}
</html>
""",
    )
    return written + [index]
