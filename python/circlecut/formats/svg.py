"""SVG drawings in and out (optional extra ``circlecut[svg]``: svgelements parses paths and transforms).

``<polyline>``, ``<polygon>``, ``<rect>`` and ``<path>`` are control polygons: straight segments as
they are, and a curved segment (cubic, quadratic, arc) contributes its end point, or is flattened
to within ``flatten_tolerance`` if one is given. A path's subpaths are curves of their own, closed
when they end with ``Z``. Transforms of the element and its groups are applied before smoothing, so
that the scheme sees the drawing as it is shown; each smoothed shape becomes a ``<path>`` in the same
place, with its other attributes (id, class, style, transform …) kept and its points mapped back into
its own coordinates. Everything else of the document is kept. Shapes inside ``<defs>``, ``<symbol>``,
``<marker>``, ``<pattern>``, ``<mask>`` and ``<clipPath>`` are left alone.

>>> drawing = read('<svg xmlns="http://www.w3.org/2000/svg"><g transform="translate(10 0)">'
...                       '<polygon id="tri" points="0,0 4,0 0,3"/></g></svg>')
>>> drawing.curves[0].points.tolist(), drawing.curves[0].where
([[10.0, 0.0], [14.0, 0.0], [10.0, 3.0]], 'polygon#tri')
"""

from __future__ import annotations

import contextlib
import io
import math
import re
import xml.etree.ElementTree as ET
from typing import Any

import numpy as np

from ..document import Curve, Document
from ..errors import FormatError, MissingDependencyError

SVG_NS = "http://www.w3.org/2000/svg"
SHAPES = ("polyline", "polygon", "rect", "path")
HIDDEN = ("defs", "symbol", "marker", "pattern", "mask", "clipPath", "metadata")
GEOMETRY = ("points", "x", "y", "width", "height", "rx", "ry", "d", "pathLength")
#: The most pieces one curved segment is flattened into.
MAX_FLATTEN_PIECES = 1 << 12


def _svgelements() -> Any:
    try:
        import svgelements
    except ImportError:
        raise MissingDependencyError(
            "SVG needs the optional extra: pip install 'circlecut[svg]' (svgelements)"
        ) from None
    return svgelements


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1] if isinstance(tag, str) else ""


def _number(value: float) -> str:
    """The shortest text that reads back to the same float; whole numbers without a point."""
    value = float(value)
    return str(int(value)) if value == int(value) and abs(value) < 1e15 else repr(value)


class SvgDocument(Document):
    """A parsed SVG drawing: its ``curves`` (world coordinates, to be smoothed in place) and
    ``write()``, the drawing with every smoothed shape replaced by a ``<path>``."""

    format = "svg"

    def __init__(self, text: str, flatten_tolerance: float | None = None):
        self._s = _svgelements()
        if flatten_tolerance is not None and not (flatten_tolerance > 0 and math.isfinite(flatten_tolerance)):
            raise FormatError(f"flatten tolerance must be a finite number > 0, got {flatten_tolerance!r}")
        self._flatten = flatten_tolerance
        try:
            # Keep the document's own prefixes (inkscape:, sodipodi: …) instead of ns0:, ns1:.
            for _, (prefix, uri) in ET.iterparse(io.StringIO(text), events=("start-ns",)):
                # A reserved ns<digits> prefix is refused: ElementTree picks its own.
                with contextlib.suppress(ValueError):
                    ET.register_namespace(prefix, uri)
            self._root = ET.fromstring(text)
        except ET.ParseError as exc:
            raise FormatError(f"SVG: {exc}") from None
        if _local(self._root.tag) != "svg":
            raise FormatError(f"SVG: the document element is <{_local(self._root.tag)}>, not <svg>")
        self._ns = self._root.tag[: self._root.tag.index("}") + 1] if self._root.tag.startswith("{") else ""
        self.curves: list[Curve] = []
        self._shapes: list[Any] = []  # (element, parent, matrix, [(curve index or fixed point, closed)])
        self._counts: dict[str, int] = {}
        self._replaced: set[int] = set()  # shapes already turned into <path> by an earlier text()
        self._walk(self._root, None, self._s.Matrix())

    def _walk(self, element: ET.Element, parent: ET.Element | None, matrix: Any) -> None:
        tag = _local(element.tag)
        if tag in HIDDEN:
            return
        transform = element.get("transform")
        if transform:
            matrix = self._s.Matrix(transform) * matrix  # the element's own transform acts first
        if tag in SHAPES and parent is not None:
            self._counts[tag] = self._counts.get(tag, 0) + 1
            label = f"{tag}#{element.get('id')}" if element.get("id") else f"{tag} {self._counts[tag] - 1}"
            self._shape(element, parent, matrix, label)
        for child in list(element):
            self._walk(child, element, matrix)

    def _shape(self, element: ET.Element, parent: ET.Element, matrix: Any, label: str) -> None:
        s = self._s
        try:
            if _local(element.tag) == "path":
                path = s.Path(element.get("d", ""))
            elif _local(element.tag) == "rect":
                values = {
                    k: self._length(element, k, label)
                    for k in ("x", "y", "width", "height", "rx", "ry")
                    if element.get(k) is not None
                }
                if values.get("width", 0) <= 0 or values.get("height", 0) <= 0:
                    raise FormatError(f"{label}: a rect needs a width and a height > 0")
                path = s.Path(s.Rect(**values))
            else:
                listed = element.get("points", "")
                if not re.fullmatch(r"[\s,0-9eE.+\-]*", listed):
                    raise FormatError(f"{label}: points must be numbers, got {listed[:40]!r}")
                shape = s.Polygon(listed) if _local(element.tag) == "polygon" else s.Polyline(listed)
                path = s.Path(shape)
            path = path * matrix
            path.reify()
        except FormatError:
            raise
        except Exception as exc:  # svgelements reports malformed data in many ways
            raise FormatError(f"{label}: cannot read its geometry ({type(exc).__name__}: {exc})"[:200]) from None
        if abs(matrix.a * matrix.d - matrix.b * matrix.c) == 0:
            raise FormatError(f"{label}: its transform is not invertible, so the result cannot be drawn in place")
        closed_shape = _local(element.tag) in ("polygon", "rect")
        parts: list[tuple[Any, bool]] = []
        subpaths = list(path.as_subpaths())
        for k, sub in enumerate(subpaths):
            points, closed = self._points(list(sub), f"{label} subpath {k}")
            closed = closed or closed_shape
            if closed and len(points) > 1 and points[-1] == points[0]:
                points.pop()
            if len(points) < 2 or (closed and len(points) < 3):
                parts.append((points, closed))  # nothing to smooth: written back as it is
                continue
            if not np.isfinite(points).all():
                raise FormatError(f"{label} subpath {k}: a coordinate is not finite")
            where = label if len(subpaths) == 1 else f"{label} subpath {k}"
            parts.append((len(self.curves), closed))
            self.curves.append(Curve(np.array(points, dtype=np.float64), closed, where=where))
        if parts:
            self._shapes.append((element, parent, matrix, parts))

    def _length(self, element: ET.Element, name: str, label: str) -> float:
        value = (element.get(name) or "").strip()
        if re.fullmatch(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?(px|mm|cm|in|pt|pc)?", value):
            length = self._s.Length(value).value(ppi=96.0)
            if isinstance(length, float) and math.isfinite(length):
                return length
        raise FormatError(f"{label}: {name}={value!r} is not an absolute length (a number, px, mm, cm, in, pt or pc)")

    def _points(self, segments: list[Any], label: str) -> tuple[list[list[float]], bool]:
        s = self._s
        points, closed = [], False
        for seg in segments:
            if isinstance(seg, s.Close):
                closed = True
                continue
            if seg.end is None:
                continue
            if isinstance(seg, (s.Move, s.Line)) or self._flatten is None:
                points.append([float(seg.end.x), float(seg.end.y)])
            else:
                points.extend(self._flattened(seg, label))
        return points, closed

    def _flattened(self, seg: Any, label: str) -> list[list[float]]:
        """Points along a curved segment (its start excluded), each piece within the tolerance of
        the curve at its midpoint."""
        pieces = 1
        while True:
            t = np.linspace(0.0, 1.0, pieces + 1)
            pts = np.array([[p.x, p.y] for p in (seg.point(v) for v in t)], dtype=np.float64)
            mids = np.array([[p.x, p.y] for p in (seg.point(v) for v in (t[:-1] + t[1:]) / 2)])
            chords = (pts[:-1] + pts[1:]) / 2
            if np.hypot(*(mids - chords).T).max() <= self._flatten or pieces >= MAX_FLATTEN_PIECES:
                return pts[1:].tolist()
            pieces *= 2

    def write(self) -> str:
        """The drawing with the curves' current points, each shape a ``<path>`` where it was."""
        for k, (element, parent, matrix, parts) in enumerate(self._shapes):
            back = ~matrix
            commands = []
            for part, closed in parts:
                points = self.curves[part].points if isinstance(part, int) else part
                points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
                if len(points):
                    local = np.column_stack(
                        [
                            back.a * points[:, 0] + back.c * points[:, 1] + back.e,
                            back.b * points[:, 0] + back.d * points[:, 1] + back.f,
                        ]
                    )
                    commands.append(_path_data(local, closed))
            if k not in self._replaced:
                path = ET.Element(f"{self._ns}path", {a: v for a, v in element.attrib.items() if a not in GEOMETRY})
                path.tail = element.tail
                index = list(parent).index(element)
                parent.remove(element)
                parent.insert(index, path)
                self._shapes[k] = (path, parent, matrix, parts)
                self._replaced.add(k)
                element = path
            element.set("d", " ".join(commands))
        return ET.tostring(self._root, encoding="unicode") + "\n"


def read(text: str, flatten_tolerance: float | None = None) -> SvgDocument:
    """An SVG drawing; curved segments count by their end points unless ``flatten_tolerance`` is given."""
    return SvgDocument(text, flatten_tolerance)


def _path_data(points: np.ndarray, closed: bool) -> str:
    coords = [f"{_number(x)},{_number(y)}" for x, y in points]
    return "M" + coords[0] + ("L" + " ".join(coords[1:]) if len(coords) > 1 else "") + ("Z" if closed else "")


def fresh(curves: list[Curve]) -> str:
    """A new drawing of the curves, coordinates as they are (SVG's y axis points down), in a viewBox
    fitted around them with a margin."""
    arrays = [np.asarray(c.points, dtype=np.float64).reshape(-1, 2) for c in curves]
    every = np.vstack(arrays) if arrays else np.zeros((0, 2))
    lo, hi = (every.min(0), every.max(0)) if len(every) else (np.zeros(2), np.ones(2))
    span = float(max((hi - lo).max(), 1e-9))
    margin = span * 0.05
    box = [lo[0] - margin, lo[1] - margin, hi[0] - lo[0] + 2 * margin, hi[1] - lo[1] + 2 * margin]
    parts = [f'<svg xmlns="{SVG_NS}" viewBox="{" ".join(_number(v) for v in box)}">']
    for curve, points in zip(curves, arrays):
        if len(points):
            parts.append(
                f'<path d="{_path_data(points, curve.closed)}" fill="none" stroke="#1f5fbf" '
                'stroke-width="1.5" vector-effect="non-scaling-stroke" stroke-linejoin="round"/>'
            )
    parts.append("</svg>")
    return "\n".join(parts) + "\n"
