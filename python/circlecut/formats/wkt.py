"""WKT out (``.wkt``): one geometry per line, per curve. Without arcs an open curve is a
``LINESTRING`` and a closed one a ``POLYGON``; with arcs (``--arcs``) the curved types PostGIS reads:
a ``CIRCULARSTRING`` when every piece is an arc (each named by its start, its midpoint and its end),
else a ``COMPOUNDCURVE`` of straight parts and circular strings; a closed curve the ``CURVEPOLYGON``
of it. Written, not read.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..document import Curve, Document
from ..errors import FormatError


def _n(value: float) -> str:
    value = float(value)
    return str(int(value)) if value == int(value) and abs(value) < 1e15 else repr(value)


def _xy(p: Any) -> str:
    return f"{_n(p[0])} {_n(p[1])}"


def read(text: str) -> Document:
    raise FormatError("WKT is written, not read: give curves (.json, .csv), a map (.geojson) or a drawing")


def curve_text(spline: Any) -> str:
    """An arc spline as a CIRCULARSTRING or a COMPOUNDCURVE of its straight and circular runs."""
    mids = spline.midpoints()
    ends = spline.ends.copy()
    if spline.closed:
        ends[-1] = spline.starts[0]  # the ring closes exactly
    runs: list[tuple[bool, list[str]]] = []
    for k in range(len(spline)):
        arc = bool(spline.is_arc[k])
        if not runs or runs[-1][0] != arc:
            runs.append((arc, [_xy(spline.starts[k])]))
        if arc:
            runs[-1][1].append(_xy(mids[k]))
        runs[-1][1].append(_xy(ends[k]))
    if len(runs) == 1 and runs[0][0]:
        return f"CIRCULARSTRING({', '.join(runs[0][1])})"
    parts = [f"CIRCULARSTRING({', '.join(c)})" if arc else f"({', '.join(c)})" for arc, c in runs]
    return f"COMPOUNDCURVE({', '.join(parts)})"


def write_curves(curves: list[Curve]) -> str:
    """One geometry per curve, one per line."""
    lines = []
    for index, curve in enumerate(curves):
        points = np.asarray(curve.points, dtype=np.float64).reshape(-1, 2)
        if not np.isfinite(points).all():
            raise FormatError(f"{curve.where or f'curve {index}'}: a point is not finite")
        spline = curve.arcs
        if spline is not None and len(spline):
            text = curve_text(spline)
            lines.append(f"CURVEPOLYGON({text})" if spline.closed else text)
        elif curve.closed and len(points) >= 3:
            ring = np.vstack([points, points[:1]])
            lines.append(f"POLYGON(({', '.join(_xy(p) for p in ring)}))")
        elif len(points) >= 2:
            lines.append(f"LINESTRING({', '.join(_xy(p) for p in points)})")
        else:
            lines.append("LINESTRING EMPTY")
    return "\n".join(lines) + "\n"
