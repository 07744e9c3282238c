"""WKT out (``.wkt``): one geometry per line. A map (GeoJSON, TopoJSON) gives one per feature, with
its holes and parts: ``POLYGON``, ``MULTIPOLYGON``, ``LINESTRING``, ``MULTILINESTRING``; with arcs
(``--arcs``) the curved types PostGIS reads: ``CURVEPOLYGON`` and ``MULTISURFACE``, ``MULTICURVE``,
and for each ring or line a ``CIRCULARSTRING`` when every piece is an arc (each named by its start,
its midpoint and its end), else a ``COMPOUNDCURVE`` of straight parts and circular strings. Other
documents give one geometry per curve. Written, not read.

>>> import numpy as np
>>> from circlecut.arcs import ArcSpline
>>> half = ArcSpline([[1, 0, -1, 0, 0, 0, np.pi], [-1, 0, 1, 0, np.nan, np.nan, 0]], closed=True)
>>> polygon_text([(half, half.sample(), True), (None, np.array([[0, 0.5], [0.5, 0.5], [0, 0.2]]), True)])
'CURVEPOLYGON(COMPOUNDCURVE(CIRCULARSTRING(1 0, 0 1, -1 0), (-1 0, 1 0)), (0 0.5, 0.5 0.5, 0 0.2, 0 0.5))'
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..document import Curve, Document
from ..errors import FormatError

#: One ring or line of a geometry: its arc spline (None: a polyline), its points, whether it is closed.
Part = tuple[Any, NDArray[np.float64], bool]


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


def _curved(part: Part) -> bool:
    """Whether a part is written as a curve: it has pieces, and a ring enough of them to close (an
    arc, or three segments; a collapsed ring is written as its points)."""
    spline = part[0]
    if spline is None or not len(spline):
        return False
    return not part[2] or len(spline) >= 3 or bool(spline.is_arc.any())


def _positions(part: Part) -> str:
    """A part's points as a coordinate list, a ring's first again at its end."""
    points = np.asarray(part[1], dtype=np.float64).reshape(-1, 2)
    if not np.isfinite(points).all():
        raise FormatError("WKT: a point is not finite")
    if part[2] and len(points):
        # A ring that quantisation collapsed keeps its place, padded with its first position to the
        # 4 a ring needs (as topojson-client does), so that readers accept it.
        points = np.vstack([points] + [points[:1]] * max(1, 4 - len(points)))
    return f"({', '.join(_xy(p) for p in points)})"


def _member(part: Part) -> str:
    """A ring or line inside a curved geometry: its curve, or its bare coordinate list."""
    return curve_text(part[0]) if _curved(part) else _positions(part)


def _checked(parts: Sequence[Part]) -> None:
    for part in parts:
        if _curved(part) and not np.isfinite(part[0].pieces[:, :4]).all():
            raise FormatError("WKT: a point of an arc is not finite")


def polygon_text(rings: Sequence[Part]) -> str:
    """A polygon, its shell first and then its holes: a ``CURVEPOLYGON`` when a ring has arcs."""
    _checked(rings)
    if not rings:
        return "POLYGON EMPTY"
    if any(_curved(r) for r in rings):
        return f"CURVEPOLYGON({', '.join(_member(r) for r in rings)})"
    return f"POLYGON({', '.join(_positions(r) for r in rings)})"


def multipolygon_text(polygons: Sequence[Sequence[Part]]) -> str:
    """Polygons of one feature: a ``MULTISURFACE`` when a ring has arcs."""
    if not polygons:
        return "MULTIPOLYGON EMPTY"
    if any(_curved(r) for rings in polygons for r in rings):
        return f"MULTISURFACE({', '.join(polygon_text(rings) for rings in polygons)})"
    return f"MULTIPOLYGON({', '.join(polygon_text(rings)[len('POLYGON') :] for rings in polygons)})"


def line_text(line: Part) -> str:
    """An open curve: its ``CIRCULARSTRING`` or ``COMPOUNDCURVE``, else a ``LINESTRING``."""
    _checked([line])
    if _curved(line):
        return curve_text(line[0])
    return "LINESTRING EMPTY" if len(line[1]) < 2 else f"LINESTRING{_positions(line)}"


def multiline_text(lines: Sequence[Part]) -> str:
    """Lines of one feature: a ``MULTICURVE`` when a line has arcs."""
    _checked(lines)
    if not lines:
        return "MULTILINESTRING EMPTY"
    if any(_curved(line) for line in lines):
        return f"MULTICURVE({', '.join(_member(line) for line in lines)})"
    return f"MULTILINESTRING({', '.join(_positions(line) for line in lines)})"


def point_text(kind: str, coordinates: Any) -> str:
    """A ``POINT`` or ``MULTIPOINT`` of GeoJSON coordinates (2 or 3 numbers a position)."""
    positions = [coordinates] if kind == "Point" else coordinates
    if not isinstance(positions, list) or not positions or positions == [[]]:
        return f"{kind.upper()} EMPTY"
    try:
        numbers = [[float(v) for v in p] for p in positions]
    except (TypeError, ValueError):
        raise FormatError(f"WKT: a {kind}'s coordinates must be positions of numbers") from None
    dims = {len(p) for p in numbers}
    if len(dims) != 1 or not dims <= {2, 3} or not np.isfinite(numbers).all():
        raise FormatError(f"WKT: a {kind}'s positions must be 2 or 3 finite numbers each")
    z = " Z" if dims == {3} else ""
    text = [" ".join(_n(v) for v in p) for p in numbers]
    if kind == "Point":
        return f"POINT{z}({text[0]})"
    return f"MULTIPOINT{z}({', '.join(f'({t})' for t in text)})"


def geometry_text(geometry: Any, part: Callable[[Any], Part]) -> str:
    """A GeoJSON geometry (an object with ``type`` and ``coordinates`` or ``geometries``) as WKT, its
    rings and lines made parts by ``part`` (called with each, as the coordinates hold them); a null
    geometry is an empty collection."""
    if not isinstance(geometry, dict) or geometry.get("type") is None:
        return "GEOMETRYCOLLECTION EMPTY"
    kind = geometry["type"]
    coordinates: Any = geometry.get("coordinates")
    if kind == "GeometryCollection":
        members = [geometry_text(g, part) for g in geometry.get("geometries") or []]
        return f"GEOMETRYCOLLECTION({', '.join(members)})" if members else "GEOMETRYCOLLECTION EMPTY"
    if kind in ("Point", "MultiPoint"):
        return point_text(kind, coordinates)
    if kind == "LineString":
        return line_text(part(coordinates))
    if kind == "MultiLineString":
        return multiline_text([part(c) for c in coordinates])
    if kind == "Polygon":
        return polygon_text([part(c) for c in coordinates])
    if kind == "MultiPolygon":
        return multipolygon_text([[part(c) for c in rings] for rings in coordinates])
    raise FormatError(f"WKT: no geometry of type {kind!r}")


def curve_part(curve: Curve) -> Part:
    """A document's curve as a part: its arc spline (when it has one), its points, closed."""
    return (curve.arcs, np.asarray(curve.points, dtype=np.float64).reshape(-1, 2), curve.closed)


def write_curves(curves: list[Curve]) -> str:
    """One geometry per curve, one per line."""
    lines = []
    for index, curve in enumerate(curves):
        part = curve_part(curve)
        try:
            if curve.closed and (_curved(part) or len(part[1]) >= 3):
                lines.append(polygon_text([part]))
            else:
                lines.append(line_text((part[0], part[1], False)))
        except FormatError as exc:
            raise FormatError(f"{curve.where or f'curve {index}'}: {str(exc).removeprefix('WKT: ')}") from None
    return "\n".join(lines) + "\n"
