"""The file formats: one registry of readers and writers over one model (``circlecut.document``).
Each format only converts: ``read`` turns text into a ``Document`` of ``Curve`` objects, the
document's ``write()`` gives it back with the curves' current points, and ``write_curves(curves)`` writes
the curves as a new document of that format. Smoothing is elsewhere (``circlecut.smooth``).

>>> from circlecut import formats
>>> doc = formats.read("[[0, 0], [4, 0], [1, 3]]", "json")
>>> formats.convert(doc, "csv")
'0.0,0.0\\n4.0,0.0\\n1.0,3.0\\n'
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

import numpy as np

from ..document import Curve, Document
from ..errors import FormatError
from . import csvpoints, dxf, gcode, geojson, jsonpoints, svg, topojson, wkt
from .files import parse_json, read_text, write_atomic


@dataclass(frozen=True)
class ReadSettings:
    """What a reader may need beyond the text: whether JSON and CSV curves without a closed flag
    are closed, how finely SVG curved segments are flattened (None: 1/1000 of the drawing's diagonal)
    or whether they count by their end points (``svg_curves="endpoints"``), and whether a TopoJSON
    topology is smoothed arc by arc (keeping shared borders shared) or ring by ring."""

    default_closed: bool = True
    flatten_tolerance: float | None = None
    topology: bool = True
    svg_curves: str = "flatten"


@dataclass(frozen=True)
class WriteSettings:
    """What a writer may need beyond the curves: DXF arcs as ARC and LINE entities instead of bulges
    (``dxf_entities``), and how a G-code program moves (``machine``; its units are a new DXF's too)."""

    dxf_entities: bool = False
    machine: gcode.Machine = field(default_factory=gcode.Machine)


@dataclass(frozen=True)
class Format:
    name: str
    extensions: tuple[str, ...]
    summary: str
    read: Callable[[str, ReadSettings], Document]
    write_curves: Callable[[list[Curve], WriteSettings], str]
    #: Whether the format has arcs of its own (``Curve.arcs`` written as arcs).
    arcs: bool = False
    #: Whether circlecut reads it (G-code and WKT are written only).
    reads: bool = True
    #: ``write_curves`` in pieces that join to its text, where the format writes large documents (None:
    #: one piece).
    write_curves_chunks: Callable[[list[Curve], WriteSettings], Iterator[str]] | None = None


FORMATS: dict[str, Format] = {
    f.name: f
    for f in (
        Format(
            "json",
            (".json",),
            "a list of [x, y], a curve object or a list of them",
            lambda text, s: jsonpoints.read(text, s.default_closed),
            lambda curves, w: jsonpoints.write_curves(curves),
            write_curves_chunks=lambda curves, w: jsonpoints.write_curves_chunks(curves),
        ),
        Format(
            "csv",
            (".csv",),
            "x,y rows, a blank line between curves",
            lambda text, s: csvpoints.read(text, s.default_closed),
            lambda curves, w: csvpoints.write_curves(curves),
        ),
        Format(
            "geojson",
            (".geojson",),
            "GeoJSON: lines open, polygon rings closed",
            lambda text, s: geojson.read(text),
            lambda curves, w: geojson.write_curves(curves),
        ),
        Format(
            "topojson",
            (".topojson",),
            "TopoJSON: every arc once, so shared borders stay shared",
            lambda text, s: topojson.read(text, s.topology),
            lambda curves, w: topojson.write_curves(curves),
        ),
        Format(
            "svg",
            (".svg",),
            "SVG: polylines, polygons, rects and paths; arcs as path A commands",
            lambda text, s: svg.read(text, s.flatten_tolerance, s.svg_curves),
            lambda curves, w: svg.write_curves(curves),
            arcs=True,
        ),
        Format(
            "dxf",
            (".dxf",),
            "DXF: LWPOLYLINE and 2-D POLYLINE (needs circlecut[dxf]); arcs as bulges or ARC entities",
            lambda text, s: dxf.read(text),
            lambda curves, w: dxf.write_curves(curves, w.dxf_entities, w.machine.units),
            arcs=True,
        ),
        Format(
            "gcode",
            (".gcode", ".nc"),
            "G-code (written only): G1 segments, G2/G3 arcs",
            lambda text, s: gcode.read(text),
            lambda curves, w: gcode.write_curves(curves, w.machine),
            arcs=True,
            reads=False,
        ),
        Format(
            "wkt",
            (".wkt",),
            "WKT (written only): one geometry per feature or curve; arcs as CIRCULARSTRING and COMPOUNDCURVE",
            lambda text, s: wkt.read(text),
            lambda curves, w: wkt.write_curves(curves),
            arcs=True,
            reads=False,
        ),
    )
}


def _known() -> str:
    return ", ".join(FORMATS)


#: The formats written as JSON: which of them a text holds is told by its content.
JSON_FORMATS = ("json", "geojson", "topojson")


def format_of(path: str | None, given: str | None = None, fallback: str = "json") -> str:
    """The format a file's name gives.

    Parameters
    ----------
    path : str or None
        The file's name; ``-`` or None is standard input or output.
    given : str, optional
        A format named outright (``--from``, ``--to``), which wins.
    fallback : str, default "json"
        The format without a name, and what a ``.json`` name means when it is GeoJSON or TopoJSON
        (a document's own format: world-atlas names its TopoJSON files ``.json``).

    Returns
    -------
    str
        A key of ``FORMATS``.

    Raises
    ------
    FormatError
        An unknown format, or an extension that names none.

    Examples
    --------
    >>> from circlecut import formats
    >>> formats.format_of("roads.geojson"), formats.format_of("countries.json", fallback="topojson")
    ('geojson', 'topojson')
    """
    if given:
        if given not in FORMATS:
            raise FormatError(f"unknown format {given!r} (known: {_known()})")
        return given
    if path and path != "-":
        ext = os.path.splitext(path)[1].lower()
        if ext == ".json" and fallback in JSON_FORMATS:
            return fallback
        for fmt in FORMATS.values():
            if ext in fmt.extensions:
                return fmt.name
        extensions = ", ".join(e for f in FORMATS.values() for e in f.extensions)
        raise FormatError(f"cannot tell the format of {path!r} from its extension (use {extensions}, or --from/--to)")
    return fallback


#: The "type" members that make a JSON object a GeoJSON document.
GEOJSON_TYPES = (
    "FeatureCollection",
    "Feature",
    "GeometryCollection",
    "Point",
    "MultiPoint",
    "LineString",
    "MultiLineString",
    "Polygon",
    "MultiPolygon",
)


def detect(text: str) -> str:
    """The format of a document by its look.

    Parameters
    ----------
    text : str
        The document.

    Returns
    -------
    str
        ``"svg"``, ``"dxf"``, ``"topojson"``, ``"geojson"``, ``"json"``, else ``"csv"``.

    Examples
    --------
    >>> from circlecut import formats
    >>> formats.detect('{"type": "Topology", "objects": {}, "arcs": []}'), formats.detect("0,0\\n1,0")
    ('topojson', 'csv')
    """
    head = text.lstrip()[:4096]
    if head.startswith("<"):
        return "svg"
    if head.startswith("0") and "SECTION" in head[:200]:
        return "dxf"
    if head.startswith("{"):
        kind = _json_type(text)
        if kind == "Topology":
            return "topojson"
        return "geojson" if kind in GEOJSON_TYPES else "json"
    return "json" if head.startswith("[") else "csv"


_LEADING_TYPE = re.compile(r'\s*\{\s*"type"\s*:\s*"([A-Za-z]+)"')


def _json_type(text: str) -> str | None:
    """The top-level "type" of a JSON object: read without parsing the document when it comes first
    (as it does in GeoJSON and TopoJSON files), else from the parsed object."""
    match = _LEADING_TYPE.match(text)
    if match:
        return match.group(1)
    try:
        data = parse_json(text, "JSON")
    except FormatError:
        return None
    return data.get("type") if isinstance(data, dict) and isinstance(data.get("type"), str) else None


def json_format(text: str, fmt: str) -> str:
    """Which JSON format ``text`` holds, when ``fmt`` (from a name or an extension) is one of them:
    GeoJSON, TopoJSON and JSON curves are told apart by content, whatever the file is called
    (world-atlas's TopoJSON is ``countries-110m.json``). Other formats, and text that is not JSON,
    stay ``fmt``, so that its own reader names what is wrong."""
    if fmt not in JSON_FORMATS:
        return fmt
    head = text.lstrip()[:1]
    if head == "[":
        return "json"
    if head != "{":
        return fmt
    if fmt == "json":
        found = detect(text)
    else:
        # A .geojson or .topojson name is trusted unless the first member says otherwise: a big
        # file is not parsed twice to be sure.
        match = _LEADING_TYPE.match(text)
        kind = match.group(1) if match else None
        found = "topojson" if kind == "Topology" else "geojson" if kind in GEOJSON_TYPES else fmt
    return found if found in JSON_FORMATS else fmt


def read(text: str, fmt: str, settings: ReadSettings | None = None) -> Document:
    """Read a document from text.

    Parameters
    ----------
    text : str
        The document.
    fmt : str
        A key of ``FORMATS``; GeoJSON, TopoJSON and JSON curves are told apart by content
        (``json_format``), and the document's ``format`` says which it was.
    settings : ReadSettings, optional
        How some formats are read (SVG end points, DXF layers).

    Returns
    -------
    Document
        Its ``curves`` (smoothed in place by ``circlecut.smooth``) and ``write()``, the document in
        its own format with the curves' current points.

    Raises
    ------
    FormatError
        An unknown format, or text that is not of it, naming the line, feature or element.

    Examples
    --------
    >>> import circlecut
    >>> from circlecut import formats
    >>> drawing = formats.read('<svg xmlns="http://www.w3.org/2000/svg"><polygon points="0,0 40,0 0,30"/></svg>', "svg")
    >>> len(circlecut.smooth(drawing, "lian4", 2).curves[0].points)
    12
    """
    if fmt not in FORMATS:
        raise FormatError(f"unknown format {fmt!r} (known: {_known()})")
    fmt = json_format(text, fmt)
    return FORMATS[fmt].read(text, settings or ReadSettings())


def read_file(path: str, fmt: str | None = None, settings: ReadSettings | None = None) -> Document:
    """Read a document from a file.

    Parameters
    ----------
    path : str
        The file; ``-`` is standard input.
    fmt : str, optional
        Its format; by default the one its extension names (``format_of``).
    settings : ReadSettings, optional
        How some formats are read.

    Returns
    -------
    Document
        As ``read`` gives it.

    Raises
    ------
    FormatError
        As ``read``; ``InputError`` for a file that cannot be read.

    Examples
    --------
    >>> import os, tempfile
    >>> from circlecut import formats
    >>> path = os.path.join(tempfile.mkdtemp(), "triangle.csv")
    >>> _ = open(path, "w").write("0,0\\n4,0\\n0,3\\n")
    >>> formats.read_file(path).curves[0].points
    [[0.0, 0.0], [4.0, 0.0], [0.0, 3.0]]
    """
    return read(read_text(path), format_of(path, fmt), settings)


def require_arcs(fmt: str) -> None:
    """A ``FormatError`` unless format ``fmt`` has arcs of its own, naming those that have."""
    if not FORMATS[fmt].arcs:
        with_arcs = ", ".join(e for f in FORMATS.values() if f.arcs for e in f.extensions)
        raise FormatError(f"{fmt} has no arcs: arcs are written to {with_arcs}")


def convert(document: Document, fmt: str, precision: int | None = None, settings: WriteSettings | None = None) -> str:
    """A document as text of a format.

    Parameters
    ----------
    document : Document
        What ``read`` gave, smoothed or not.
    fmt : str
        A key of ``FORMATS``: its own format writes the document back with everything else it
        held; another makes a new document of the curves.
    precision : int, optional
        Coordinates rounded to this many decimal places first (0 to 17; the shortest text that
        reads back to the rounded value), so that text formats stay small.
    settings : WriteSettings, optional
        How some formats are written (DXF entities, G-code machine settings).

    Returns
    -------
    str
        The text.

    Raises
    ------
    FormatError
        An unknown format, a bad precision, arcs for a format that has none.

    Examples
    --------
    >>> from circlecut import formats
    >>> print(formats.convert(formats.read("[[0.25, 0], [1, 0.5]]", "json"), "csv", precision=1), end="")
    0.2,0.0
    1.0,0.5
    """
    return "".join(convert_chunks(document, fmt, precision, settings))


def convert_chunks(
    document: Document, fmt: str, precision: int | None = None, settings: WriteSettings | None = None
) -> Iterator[str]:
    """``convert`` in pieces that join to its text, made as they are asked for: a large document
    is written, and Ctrl-C answered, piece by piece. What ``convert`` refuses is refused here before
    the first piece."""
    if fmt not in FORMATS:
        raise FormatError(f"unknown format {fmt!r} (known: {_known()})")
    if precision is not None:
        if isinstance(precision, bool) or not isinstance(precision, int) or not 0 <= precision <= 17:
            raise FormatError(f"precision must be a whole number of decimal places from 0 to 17, got {precision!r}")
        for curve in document.curves:
            curve.points = np.round(np.asarray(curve.points, dtype=np.float64).reshape(-1, 2), precision)
            if curve.arcs is not None:
                # Points and centres, not sweeps; a joint is one number, so it rounds alike on both sides.
                pieces = curve.arcs.pieces.copy()
                pieces[:, :6] = np.round(pieces[:, :6], precision)
                curve.arcs = type(curve.arcs)(pieces, curve.arcs.closed, curve.arcs.corners)
    settings = settings or WriteSettings()
    if any(curve.arcs is not None for curve in document.curves):
        require_arcs(fmt)
    if document.format == fmt:
        # A DXF drawing is always written anew, with the settings' choice of arcs.
        if isinstance(document, dxf.DxfDocument):
            return iter([document.write_with(settings.dxf_entities)])
        return document.chunks()
    converted = document.convert(fmt)
    if converted is not None:
        return iter([converted])
    chosen = FORMATS[fmt]
    if chosen.write_curves_chunks is not None:
        return chosen.write_curves_chunks(document.curves, settings)
    return iter([chosen.write_curves(document.curves, settings)])


def write_file(
    document: Document,
    path: str,
    fmt: str | None = None,
    precision: int | None = None,
    settings: WriteSettings | None = None,
) -> None:
    """Write a document to a file atomically: the whole new file, or the old one untouched.

    Parameters
    ----------
    document : Document
        What ``read`` gave, smoothed or not.
    path : str
        The file; ``-`` is standard output.
    fmt : str, optional
        The format; by default the one the extension names (the document's own for standard
        output, and for a ``.json`` name when it is GeoJSON or TopoJSON).
    precision : int, optional
        Coordinates rounded to this many decimal places first.
    settings : WriteSettings, optional
        How some formats are written.

    Returns
    -------
    None
        The file is written.

    Raises
    ------
    FormatError
        As ``convert``; ``InputError`` for a file that cannot be written (nothing is left behind).

    Examples
    --------
    >>> import os, tempfile
    >>> from circlecut import formats
    >>> path = os.path.join(tempfile.mkdtemp(), "line.geojson")
    >>> formats.write_file(formats.read('{"points": [[0, 0], [1, 1]], "closed": false}', "json"), path)
    >>> formats.read_file(path).format
    'geojson'
    """
    write_atomic(path, convert_chunks(document, format_of(path, fmt, fallback=document.format), precision, settings))


__all__ = [
    "FORMATS",
    "Format",
    "ReadSettings",
    "WriteSettings",
    "convert",
    "convert_chunks",
    "detect",
    "format_of",
    "json_format",
    "read",
    "read_file",
    "require_arcs",
    "write_atomic",
    "write_file",
]
