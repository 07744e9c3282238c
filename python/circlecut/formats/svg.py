"""SVG drawings in and out, with the standard library's XML parser only.

``<polyline>``, ``<polygon>``, ``<rect>`` and ``<path>`` are the curves: straight segments as they are,
curved ones (quadratic and cubic Béziers, elliptical arcs) flattened to within a tolerance of the
curve they draw: by default 1/1000 of the drawing's diagonal (its ``viewBox``, else its width and
height, else the shapes' extent), or ``flatten_tolerance`` in drawing units. The bound is sound: a
Bézier piece is split until its control points lie within the tolerance of its chord (the curve lies
in their convex hull); an arc piece is short enough that its sagitta is. With ``curves="endpoints"``
a curved segment counts by its end point only, as a control polygon drawn with curves would.

A path's subpaths are curves of their own, closed when they end with ``Z``. Transforms of the
element and its groups are applied first, so that the scheme sees the drawing as it is shown (but
for the y-up group of a drawing circlecut wrote from a map or points, ``write_curves``); each
smoothed shape becomes a ``<path>`` in the same place, with its other attributes (id, class, style,
transform …) kept and its points mapped back into its own coordinates. Everything else is kept.

Left alone: shapes in ``<defs>``, ``<symbol>``, ``<marker>``, ``<pattern>``, ``<mask>``,
``<clipPath>`` and ``<metadata>``; invisible shapes (``display: none``, ``visibility: hidden``, or
neither fill nor stroke); and ``<circle>``, ``<ellipse>`` and ``<line>``, which are already what they
should be (``notes`` says how many). Malformed numbers, path data and transforms are errors naming
the element.

>>> drawing = read('<svg xmlns="http://www.w3.org/2000/svg"><g transform="translate(10 0)">'
...                '<polygon id="tri" points="0,0 4,0 0,3"/></g></svg>')
>>> drawing.curves[0].points.tolist(), drawing.curves[0].where
([[10.0, 0.0], [14.0, 0.0], [10.0, 3.0]], 'polygon#tri')
"""

from __future__ import annotations

import contextlib
import io
import math
import re
import xml.etree.ElementTree as ET
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ..document import Curve, Document
from ..errors import FormatError

SVG_NS = "http://www.w3.org/2000/svg"
SHAPES = ("polyline", "polygon", "rect", "path")
LEFT_AS_THEY_ARE = ("circle", "ellipse", "line")
HIDDEN = ("defs", "symbol", "marker", "pattern", "mask", "clipPath", "metadata")
GEOMETRY = ("points", "x", "y", "width", "height", "rx", "ry", "d", "pathLength")
#: The default flattening tolerance, as a fraction of the drawing's diagonal.
FLATTEN_FRACTION = 1e-3
#: The most pieces one curved segment is flattened into.
MAX_FLATTEN_PIECES = 1 << 14
#: Pixels per unit of the absolute lengths a rect may be given in (CSS: 96 px to the inch).
UNITS = {"": 1.0, "px": 1.0, "in": 96.0, "cm": 96.0 / 2.54, "mm": 96.0 / 25.4, "pt": 96.0 / 72.0, "pc": 16.0}

_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_NUMBERS = re.compile(_NUMBER)
_LENGTH = re.compile(rf"\s*({_NUMBER})\s*(px|in|cm|mm|pt|pc)?\s*")
_TRANSFORM = re.compile(r"\s*(matrix|translate|scale|rotate|skewX|skewY)\s*\(([^)]*)\)\s*,?")
_COMMAND = re.compile(r"[MmZzLlHhVvCcSsQqTtAa]")

Matrix = tuple[float, float, float, float, float, float]  # SVG's (a, b, c, d, e, f)
IDENTITY: Matrix = (1.0, 0.0, 0.0, 1.0, 0.0, 0.0)


def _local(tag: Any) -> str:
    return tag.rsplit("}", 1)[-1] if isinstance(tag, str) else ""


def _number(value: float) -> str:
    """The shortest text that reads back to the same float; whole numbers without a point."""
    value = float(value)
    return str(int(value)) if value == int(value) and abs(value) < 1e15 else repr(value)


def _real(text: str, label: str) -> float:
    """A number of the drawing: one that float64 holds, else a ``FormatError`` naming the element."""
    value = float(text)
    if not math.isfinite(value):
        raise FormatError(f"{label}: the number {text[:24]!r} is beyond the float64 range")
    return value


def _times(m: Matrix, n: Matrix) -> Matrix:
    """``m · n``: ``n`` acts first."""
    a, b, c, d, e, f = m
    p, q, r, s, t, u = n
    return (a * p + c * q, b * p + d * q, a * r + c * s, b * r + d * s, a * t + c * u + e, b * t + d * u + f)


def _inverse(m: Matrix) -> Matrix:
    a, b, c, d, e, f = m
    det = a * d - b * c
    return (d / det, -b / det, -c / det, a / det, (c * f - d * e) / det, (b * e - a * f) / det)


def _apply(m: Matrix, points: NDArray[np.float64], label: str = "SVG") -> NDArray[np.float64]:
    a, b, c, d, e, f = m
    with np.errstate(over="ignore", invalid="ignore"):  # checked below
        out = np.column_stack([a * points[:, 0] + c * points[:, 1] + e, b * points[:, 0] + d * points[:, 1] + f])
    if not np.isfinite(out).all():
        raise FormatError(f"{label}: a point lies beyond the float64 range once transformed")
    return out


def parse_transform(text: str, label: str) -> Matrix:
    """The matrix of an SVG ``transform`` attribute; a malformed one is a ``FormatError``."""
    matrix, at = IDENTITY, 0
    counts = {"matrix": (6,), "translate": (1, 2), "scale": (1, 2), "rotate": (1, 3), "skewX": (1,), "skewY": (1,)}
    while at < len(text) and text[at:].strip():
        found = _TRANSFORM.match(text, at)
        if not found:
            raise FormatError(f"{label}: transform {text[at : at + 40]!r} is not an SVG transform")
        kind, args = found.group(1), found.group(2)
        values = [_real(v, label) for v in _NUMBERS.findall(args)]
        if len(values) not in counts[kind] or _NUMBERS.sub("", args).strip(" ,\t\r\n"):
            raise FormatError(f"{label}: {kind}({args.strip()}) takes {' or '.join(map(str, counts[kind]))} numbers")
        matrix = _times(matrix, _one_transform(kind, values))
        if not all(math.isfinite(v) for v in matrix):
            raise FormatError(f"{label}: transform {text.strip()[:40]!r} is beyond the float64 range")
        at = found.end()
    return matrix


def _one_transform(kind: str, v: list[float]) -> Matrix:
    if kind == "matrix":
        return (v[0], v[1], v[2], v[3], v[4], v[5])
    if kind == "translate":
        return (1.0, 0.0, 0.0, 1.0, v[0], v[1] if len(v) > 1 else 0.0)
    if kind == "scale":
        return (v[0], 0.0, 0.0, v[1] if len(v) > 1 else v[0], 0.0, 0.0)
    if kind == "rotate":
        t = math.radians(v[0])
        r: Matrix = (math.cos(t), math.sin(t), -math.sin(t), math.cos(t), 0.0, 0.0)
        if len(v) == 3:
            return _times(_times((1.0, 0.0, 0.0, 1.0, v[1], v[2]), r), (1.0, 0.0, 0.0, 1.0, -v[1], -v[2]))
        return r
    if kind == "skewX":
        return (1.0, 0.0, math.tan(math.radians(v[0])), 1.0, 0.0, 0.0)
    return (1.0, math.tan(math.radians(v[0])), 0.0, 1.0, 0.0, 0.0)


def parse_points(text: str, label: str) -> list[tuple[float, float]]:
    """The points of a ``points`` attribute: numbers separated by whitespace or commas, in pairs."""
    tokens = [t for t in re.split(r"[\s,]+", text.strip()) if t]
    if not all(re.fullmatch(_NUMBER, t) for t in tokens):
        bad = next(t for t in tokens if not re.fullmatch(_NUMBER, t))
        raise FormatError(f"{label}: points must be numbers, got {bad[:20]!r}")
    if len(tokens) % 2:
        raise FormatError(f"{label}: points hold an odd count of numbers ({len(tokens)})")
    values = [_real(t, label) for t in tokens]
    return list(zip(values[0::2], values[1::2]))


class _Path:
    """Path data as absolute segments: ('M', p), ('L', p), ('Q', c, p), ('C', c1, c2, p),
    ('A', rx, ry, rotation, large, sweep, p), ('Z',). Read with a cursor, so that an arc's flags may
    run into the numbers after them (``a1 1 0 01 10 10``), as SVG allows."""

    ARITY: ClassVar[dict[str, int]] = {"M": 2, "L": 2, "H": 1, "V": 1, "C": 6, "S": 4, "Q": 4, "T": 2, "A": 7, "Z": 0}
    _SPACE: ClassVar[re.Pattern[str]] = re.compile(r"[\s,]*")
    _NUMBER_AT: ClassVar[re.Pattern[str]] = re.compile(_NUMBER)

    def __init__(self, text: str, label: str):
        self.text, self.at, self.label = text, 0, label
        self.segments: list[tuple[Any, ...]] = []
        self._parse()

    def _skip(self) -> None:
        self.at = self._SPACE.match(self.text, self.at).end()  # type: ignore[union-attr]

    def _number(self, command: str) -> float:
        self._skip()
        found = self._NUMBER_AT.match(self.text, self.at)
        if not found:
            near = self.text[self.at : self.at + 20].strip()
            raise FormatError(f"{self.label}: path command {command} needs a number, got {near or 'the end'!r}")
        self.at = found.end()
        return _real(found.group(0), self.label)

    def _flag(self) -> bool:
        self._skip()
        if self.at < len(self.text) and self.text[self.at] in "01":
            self.at += 1
            return self.text[self.at - 1] == "1"
        raise FormatError(f"{self.label}: an arc's flags must be 0 or 1")

    def _more_numbers(self) -> bool:
        self._skip()
        return bool(self._NUMBER_AT.match(self.text, self.at))

    def _parse(self) -> None:
        pos = start = np.zeros(2)
        last_control: NDArray[np.float64] | None = None
        last_kind, command = "", ""
        while True:
            self._skip()
            if self.at >= len(self.text):
                return
            char = self.text[self.at]
            if _COMMAND.fullmatch(char):
                command = char
                self.at += 1
            elif not command or command in "Zz":
                raise FormatError(
                    f"{self.label}: path data must go on with a command, got {self.text[self.at : self.at + 20]!r}"
                )
            upper, relative = command.upper(), command.islower()
            base = pos if relative else np.zeros(2)
            if upper == "Z":
                self.segments.append(("Z",))
                pos, last_control, last_kind = start, None, "Z"
                continue
            if upper == "A":
                rx, ry, rotation = abs(self._number(command)), abs(self._number(command)), self._number(command)
                large, sweep = self._flag(), self._flag()
                end = base + np.array([self._number(command), self._number(command)])
                self.segments.append(("A", rx, ry, rotation, large, sweep, end))
                pos, last_control = end, None
            else:
                values = [self._number(command) for _ in range(self.ARITY[upper])]
                pos, last_control = self._segment(upper, relative, values, base, pos, last_control, last_kind)
                if upper == "M":
                    start = pos
                    command = "l" if relative else "L"  # further pairs are lines
            last_kind = upper
            if not np.isfinite(pos).all():
                raise FormatError(f"{self.label}: a coordinate is not finite")
            if not self._more_numbers() and self.at < len(self.text) and not _COMMAND.fullmatch(self.text[self.at]):
                raise FormatError(f"{self.label}: path data {self.text[self.at : self.at + 20]!r} is not SVG path data")

    def _segment(
        self,
        upper: str,
        relative: bool,
        values: list[float],
        base: NDArray[np.float64],
        pos: NDArray[np.float64],
        last_control: NDArray[np.float64] | None,
        last_kind: str,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
        """Appends one segment; returns the new position and the control point a smooth curve mirrors."""

        def point(k: int) -> NDArray[np.float64]:
            return np.asarray(base + np.array(values[k : k + 2]), dtype=np.float64)

        if upper == "M":
            self.segments.append(("M", point(0)))
            return point(0), None
        if upper in ("L", "H", "V"):
            if upper == "H":
                end = np.array([base[0] + values[0], pos[1]])
            elif upper == "V":
                end = np.array([pos[0], base[1] + values[0]])
            else:
                end = point(0)
            self.segments.append(("L", end))
            return end, None
        if upper in ("C", "S"):
            if upper == "C":
                c1, c2, end = point(0), point(2), point(4)
            else:
                c1 = 2 * pos - last_control if last_control is not None and last_kind in "CS" else pos
                c2, end = point(0), point(2)
            self.segments.append(("C", c1, c2, end))
            return end, c2
        if upper == "Q":
            c, end = point(0), point(2)
        else:
            c = 2 * pos - last_control if last_control is not None and last_kind in "QT" else pos
            end = point(0)
        self.segments.append(("Q", c, end))
        return end, c


def _rect_path(x: float, y: float, w: float, h: float, rx: float, ry: float) -> list[tuple[Any, ...]]:
    """The segments of a rect, its corners rounded by arcs of radii rx, ry (SVG's rules)."""
    rx, ry = min(rx, w / 2), min(ry, h / 2)

    def p(px: float, py: float) -> NDArray[np.float64]:
        return np.array([px, py], dtype=np.float64)

    if rx <= 0 or ry <= 0:
        return [("M", p(x, y)), ("L", p(x + w, y)), ("L", p(x + w, y + h)), ("L", p(x, y + h)), ("Z",)]

    def arc(end: NDArray[np.float64]) -> tuple[Any, ...]:
        return ("A", rx, ry, 0.0, False, True, end)

    return [
        ("M", p(x + rx, y)),
        ("L", p(x + w - rx, y)),
        arc(p(x + w, y + ry)),
        ("L", p(x + w, y + h - ry)),
        arc(p(x + w - rx, y + h)),
        ("L", p(x + rx, y + h)),
        arc(p(x, y + h - ry)),
        ("L", p(x, y + ry)),
        arc(p(x + rx, y)),
        ("Z",),
    ]


def _flat_bezier(controls: NDArray[np.float64], tolerance: float) -> list[NDArray[np.float64]]:
    """Points along a Bézier curve (given by its control points, world coordinates), its start
    excluded: pieces split at their middle until every control point is within ``tolerance`` of the
    piece's chord."""
    out: list[NDArray[np.float64]] = []
    stack = [controls]
    while stack:
        piece = stack.pop()
        chord = piece[-1] - piece[0]
        length = float(np.hypot(*chord))
        inner = piece[1:-1] - piece[0]
        if length > 0:
            off = np.abs(inner[:, 0] * chord[1] - inner[:, 1] * chord[0]) / length
        else:
            off = np.hypot(*inner.T)
        if float(off.max()) <= tolerance or len(out) + len(stack) >= MAX_FLATTEN_PIECES:
            out.append(piece[-1])
            continue
        left, right = _split(piece)
        stack.append(right)
        stack.append(left)
    return out


def _split(controls: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """De Casteljau's split at t = ½."""
    left, right, level = [controls[0]], [controls[-1]], controls
    while len(level) > 1:
        level = (level[:-1] + level[1:]) / 2
        left.append(level[0])
        right.append(level[-1])
    return np.array(left), np.array(right[::-1])


def _flat_arc(
    start: NDArray[np.float64], seg: tuple[Any, ...], matrix: Matrix, tolerance: float
) -> list[NDArray[np.float64]]:
    """Points along an elliptical arc (SVG's endpoint form, local coordinates) mapped by ``matrix``,
    its start excluded; each piece's sagitta within ``tolerance`` in world coordinates."""
    _, rx, ry, rotation, large, sweep, end = seg
    if rx == 0 or ry == 0 or np.array_equal(start, end):
        return [_apply(matrix, end[None])[0]]
    phi = math.radians(rotation)
    cos, sin = math.cos(phi), math.sin(phi)
    dx, dy = (start - end) / 2
    x1, y1 = cos * dx + sin * dy, -sin * dx + cos * dy
    scale = (x1 / rx) ** 2 + (y1 / ry) ** 2
    if scale > 1:  # radii too small: scaled up, as SVG says
        rx, ry = rx * math.sqrt(scale), ry * math.sqrt(scale)
    num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1
    den = rx * rx * y1 * y1 + ry * ry * x1 * x1
    factor = math.sqrt(max(num, 0.0) / den) if den > 0 else 0.0
    if large == sweep:
        factor = -factor
    cx1, cy1 = factor * rx * y1 / ry, -factor * ry * x1 / rx
    mid = (start + end) / 2
    cx, cy = cos * cx1 - sin * cy1 + mid[0], sin * cx1 + cos * cy1 + mid[1]

    def angle(ux: float, uy: float, vx: float, vy: float) -> float:
        return math.atan2(ux * vy - uy * vx, ux * vx + uy * vy)

    theta = angle(1.0, 0.0, (x1 - cx1) / rx, (y1 - cy1) / ry)
    delta = angle((x1 - cx1) / rx, (y1 - cy1) / ry, (-x1 - cx1) / rx, (-y1 - cy1) / ry)
    if not sweep and delta > 0:
        delta -= 2 * math.pi
    elif sweep and delta < 0:
        delta += 2 * math.pi
    a, b, c, d = matrix[:4]
    stretch = math.sqrt(max(np.linalg.eigvalsh(np.array([[a, c], [b, d]]) @ np.array([[a, b], [c, d]]))))
    radius = max(rx, ry) * stretch
    step = 2 * math.acos(max(-1.0, 1 - tolerance / radius)) if tolerance < radius else math.pi / 2
    pieces = min(MAX_FLATTEN_PIECES, max(1, math.ceil(abs(delta) / step)))
    t = theta + delta * np.arange(1, pieces + 1) / pieces
    local = np.column_stack(
        [cx + rx * np.cos(t) * cos - ry * np.sin(t) * sin, cy + rx * np.cos(t) * sin + ry * np.sin(t) * cos]
    )
    local[-1] = end
    return list(_apply(matrix, local))


def _style(element: ET.Element) -> dict[str, str]:
    """The element's presentation: its attributes, overridden by its ``style`` declarations."""
    found = {k: element.get(k, "") for k in ("fill", "stroke", "display", "visibility") if element.get(k) is not None}
    for declaration in (element.get("style") or "").split(";"):
        name, _, value = declaration.partition(":")
        if name.strip() in ("fill", "stroke", "display", "visibility"):
            found[name.strip()] = value.strip()
    return found


class SvgDocument(Document):
    """A parsed SVG drawing: its ``curves`` (world coordinates, to be smoothed in place), ``notes`` (what
    it left as it was, and why), and ``write()``, the drawing with every smoothed shape a ``<path>``."""

    format = "svg"

    def __init__(self, text: str, flatten_tolerance: float | None = None, curves: str = "flatten"):
        if flatten_tolerance is not None and not (flatten_tolerance > 0 and math.isfinite(flatten_tolerance)):
            raise FormatError(f"flatten tolerance must be a finite number > 0, got {flatten_tolerance!r}")
        if curves not in ("flatten", "endpoints"):
            raise FormatError(f"curves must be 'flatten' or 'endpoints', got {curves!r}")
        self._curves_as = curves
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
        self.notes: dict[str, int] = {}
        # Per shape: (parent, index in it, the element, its matrix, [(curve index or fixed points, closed)]).
        self._shapes: list[tuple[ET.Element, int, ET.Element, Matrix, list[tuple[Any, bool]]]] = []
        found = self._collect()
        self._tolerance = flatten_tolerance if flatten_tolerance is not None else self._default_tolerance(found)
        for parent, index, element, matrix, label in found:
            self._shape(parent, index, element, matrix, label)

    def _collect(self) -> list[tuple[ET.Element, int, ET.Element, Matrix, str]]:
        """Every visible shape with its parent, place and matrix, walking the tree without recursion."""
        counts: dict[str, int] = {}
        found = []
        stack: list[tuple[ET.Element, ET.Element | None, int, Matrix, dict[str, str]]] = [
            (self._root, None, 0, IDENTITY, {})
        ]
        while stack:
            element, parent, index, matrix, inherited = stack.pop()
            tag = _local(element.tag)
            if tag in HIDDEN:
                continue
            label_base = f"{tag}#{element.get('id')}" if element.get("id") else None
            transform = element.get("transform")
            if transform and parent is self._root and element.get(Y_UP) == "up" and transform == "scale(1 -1)":
                transform = None  # a new drawing's flip (``write_curves``): its paths hold the source's coordinates
            if transform:
                matrix = _times(matrix, parse_transform(transform, label_base or f"<{tag}>"))
            style = {**inherited, **_style(element)}
            if style.get("display") == "none":
                continue
            if tag in SHAPES + LEFT_AS_THEY_ARE and parent is not None:
                counts[tag] = counts.get(tag, 0) + 1
                label = label_base or f"{tag} {counts[tag] - 1}"
                invisible = style.get("visibility") in ("hidden", "collapse") or (
                    style.get("fill") == "none" and style.get("stroke", "none") == "none"
                )
                if tag in LEFT_AS_THEY_ARE:
                    self.notes[tag] = self.notes.get(tag, 0) + 1
                elif invisible:
                    self.notes["invisible shape"] = self.notes.get("invisible shape", 0) + 1
                else:
                    found.append((parent, index, element, matrix, label))
            children = list(element)
            for k in range(len(children) - 1, -1, -1):
                stack.append((children[k], element, k, matrix, style))
        return found

    def _default_tolerance(self, found: list[tuple[ET.Element, int, ET.Element, Matrix, str]]) -> float:
        """1/1000 of the drawing's diagonal: its viewBox, else its width and height, else its shapes'."""
        box = self._root.get("viewBox")
        if box:
            values = [float(v) for v in _NUMBERS.findall(box)]
            if len(values) == 4 and 0 < values[2] < math.inf and 0 < values[3] < math.inf:
                return FLATTEN_FRACTION * math.hypot(values[2], values[3])
        size = [_LENGTH.fullmatch(self._root.get(k) or "") for k in ("width", "height")]
        if all(size):
            w, h = (float(m.group(1)) * UNITS[m.group(2) or ""] for m in size if m)
            if 0 < w < math.inf and 0 < h < math.inf:
                return FLATTEN_FRACTION * math.hypot(w, h)
        return 0.0  # set per shape from its own extent (see _shape)

    def _shape(self, parent: ET.Element, index: int, element: ET.Element, matrix: Matrix, label: str) -> None:
        tag = _local(element.tag)
        if abs(matrix[0] * matrix[3] - matrix[1] * matrix[2]) == 0:
            raise FormatError(f"{label}: its transform is not invertible, so the result cannot be drawn in place")
        if tag == "path":
            segments = _Path(element.get("d", ""), label).segments
        elif tag == "rect":
            v = {k: self._length(element, k, label) for k in ("x", "y", "width", "height", "rx", "ry")}
            if v["width"] <= 0 or v["height"] <= 0:
                raise FormatError(f"{label}: a rect needs a width and a height > 0")
            rx = v["rx"] if element.get("rx") is not None else v["ry"]
            ry = v["ry"] if element.get("ry") is not None else rx
            segments = _rect_path(v["x"], v["y"], v["width"], v["height"], rx, ry)
        else:
            listed = parse_points(element.get("points", ""), label)
            segments = [("M" if k == 0 else "L", np.array(p)) for k, p in enumerate(listed)]
            if tag == "polygon" and segments:
                segments.append(("Z",))
        subpaths = self._subpaths(segments, matrix, label)
        parts: list[tuple[Any, bool]] = []
        for k, (points, closed) in enumerate(subpaths):
            if closed and len(points) > 1 and np.array_equal(points[-1], points[0]):
                points = points[:-1]
            if len(points) < 2 or (closed and len(points) < 3):
                parts.append((points, closed))  # nothing to smooth: written back as it is
                continue
            where = label if len(subpaths) == 1 else f"{label} subpath {k}"
            parts.append((len(self.curves), closed))
            self.curves.append(Curve(np.ascontiguousarray(points), closed, where=where))
        if parts:
            self._shapes.append((parent, index, element, matrix, parts))

    def _subpaths(
        self, segments: list[tuple[Any, ...]], matrix: Matrix, label: str
    ) -> list[tuple[NDArray[np.float64], bool]]:
        """The subpaths in world coordinates, curved segments flattened (or their end points)."""
        tolerance = self._tolerance
        if tolerance == 0.0 and self._curves_as == "flatten":
            every = [_apply(matrix, np.array([s[-1]]), label)[0] for s in segments if s[0] != "Z"]
            extent = float(np.ptp(np.array(every), axis=0).max()) if every else 0.0
            tolerance = FLATTEN_FRACTION * extent * math.sqrt(2) if extent > 0 else 1e-9
        out: list[tuple[NDArray[np.float64], bool]] = []
        points: list[NDArray[np.float64]] = []
        local = np.zeros(2)
        start_local = np.zeros(2)

        def world(p: NDArray[np.float64]) -> NDArray[np.float64]:
            return np.asarray(_apply(matrix, p[None], label)[0], dtype=np.float64)

        for seg in segments:
            kind = seg[0]
            if kind == "M":
                if points:
                    out.append((np.array(points), False))
                local = start_local = seg[1]
                points = [world(local)]
            elif kind == "Z":
                if points:
                    out.append((np.array(points), True))
                points, local = [], start_local
            else:
                if not points:  # a segment after Z starts where the subpath started
                    points = [world(local)]
                end = seg[-1]
                if kind == "L" or self._curves_as == "endpoints":
                    points.append(world(end))
                elif kind == "A":
                    points.extend(_flat_arc(local, seg, matrix, tolerance))
                else:
                    controls = _apply(matrix, np.array([local, *seg[1:]]), label)
                    points.extend(_flat_bezier(controls, tolerance))
                local = end
        if points:
            out.append((np.array(points), False))
        for points_, _ in out:
            if not np.isfinite(points_).all():
                raise FormatError(f"{label}: a coordinate is not finite")
        return out

    def _length(self, element: ET.Element, name: str, label: str) -> float:
        value = element.get(name)
        if value is None:
            return 0.0
        found = _LENGTH.fullmatch(value)
        if found:
            length = float(found.group(1)) * UNITS[found.group(2) or ""]
            if math.isfinite(length):
                return length
        raise FormatError(
            f"{label}: {name}={value.strip()!r} is not an absolute length (a number, px, mm, cm, in, pt or pc)"
        )

    def write(self) -> str:
        """The drawing with the curves' current points, each shape a ``<path>`` where it was."""
        for k, (parent, index, element, matrix, parts) in enumerate(self._shapes):
            back = _inverse(matrix)
            commands = []
            for part, closed in parts:
                spline = self.curves[part].arcs if isinstance(part, int) else None
                if spline is not None:
                    commands.append(_arc_path_data(spline, back, self.curves[part].where or "SVG"))
                    continue
                points = self.curves[part].points if isinstance(part, int) else part
                points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
                if len(points):
                    if not np.isfinite(points).all():
                        raise FormatError(f"{self.curves[part].where}: a point is not finite")
                    commands.append(_path_data(_apply(back, points), closed))
            if _local(element.tag) != "path":
                path = ET.Element(f"{self._ns}path", {a: v for a, v in element.attrib.items() if a not in GEOMETRY})
                path.tail = element.tail
                parent[index] = path
                self._shapes[k] = (parent, index, path, matrix, parts)
                element = path
            element.set("d", " ".join(commands))
        try:
            return ET.tostring(self._root, encoding="unicode") + "\n"
        except RecursionError:  # ElementTree writes one call deeper per element level
            raise FormatError(
                "SVG: the drawing's elements are nested too deeply to write back as SVG (write another format)"
            ) from None


def read(text: str, flatten_tolerance: float | None = None, curves: str = "flatten") -> SvgDocument:
    """An SVG drawing; curved segments flattened (``flatten_tolerance``: in drawing units; default
    1/1000 of the drawing's diagonal), or with ``curves="endpoints"`` counted by their end points."""
    return SvgDocument(text, flatten_tolerance, curves)


def _path_data(points: NDArray[np.float64], closed: bool) -> str:
    coords = [f"{_number(x)},{_number(y)}" for x, y in points]
    return "M" + coords[0] + ("L" + " ".join(coords[1:]) if len(coords) > 1 else "") + ("Z" if closed else "")


def _arc_path_data(spline: Any, matrix: Matrix = IDENTITY, label: str = "SVG") -> str:
    """An arc spline as path data: ``L`` for segments, ``A`` for arcs. Through ``matrix`` a circle
    becomes an ellipse: its radii are the radius times the matrix's singular values, its x axis the
    first singular direction; a reflection reverses the sweep."""
    a, b, c, d, _, _ = matrix
    linear = np.array([[a, c], [b, d]])
    u, sigma, _ = np.linalg.svd(linear)
    rotation = math.degrees(math.atan2(u[1, 0], u[0, 0]))
    flipped = a * d - b * c < 0
    starts = _apply(matrix, spline.starts, label)
    ends = _apply(matrix, spline.ends, label)
    if not len(starts):
        return ""
    commands = [f"M{_number(starts[0, 0])},{_number(starts[0, 1])}"]
    for k in range(len(spline)):
        x, y = ends[k]
        if spline.is_arc[k]:
            r = float(spline.radii[k])
            rx, ry = r * sigma[0], r * sigma[1]
            large = int(abs(spline.sweeps[k]) > math.pi)
            sweep = int((spline.sweeps[k] > 0) != flipped)
            commands.append(
                f"A{_number(rx)},{_number(ry)} {_number(rotation)} {large} {sweep} {_number(x)},{_number(y)}"
            )
        else:
            commands.append(f"L{_number(x)},{_number(y)}")
    return " ".join(commands) + ("Z" if spline.closed else "")


#: The attribute that marks a new drawing's flipping group (``write_curves``), so that reading the
#: drawing back gives the source's coordinates, not their mirror image.
Y_UP = "data-circlecut-y"


def write_curves(curves: list[Curve]) -> str:
    """A new drawing of the curves in a viewBox fitted around them with a margin. The curves come
    from a source whose y axis points up (a map, a CAD drawing, the editor, points in a plane),
    while SVG's points down: the paths hold the coordinates exactly, inside one ``scale(1 -1)``
    group, so that north is at the top. The group is marked (``Y_UP``), and circlecut reads such a
    drawing back in the source's coordinates."""
    arrays = [np.asarray(c.points, dtype=np.float64).reshape(-1, 2) for c in curves]
    every = np.vstack(arrays) if arrays else np.zeros((0, 2))
    lo, hi = (every.min(0), every.max(0)) if len(every) else (np.zeros(2), np.ones(2))
    with np.errstate(over="ignore"):
        span = float(max((hi - lo).max(), 1e-9))
    if not np.isfinite(span * 1.1):  # the view box with its margin
        raise FormatError("SVG: the curves span more than a float64 holds, so no view box fits them: scale them down")
    margin = span * 0.05
    box = [lo[0] - margin, -hi[1] - margin, hi[0] - lo[0] + 2 * margin, hi[1] - lo[1] + 2 * margin]
    parts = [
        f'<svg xmlns="{SVG_NS}" viewBox="{" ".join(_number(v) for v in box)}">',
        "<!-- y points up, as in the source: the group below turns it the SVG way (y down) -->",
        f'<g transform="scale(1 -1)" {Y_UP}="up">',
    ]
    for curve, points in zip(curves, arrays):
        if len(points):
            data = _arc_path_data(curve.arcs) if curve.arcs is not None else _path_data(points, curve.closed)
            parts.append(
                f'<path d="{data}" fill="none" stroke="#1f5fbf" '
                'stroke-width="1.5" vector-effect="non-scaling-stroke" stroke-linejoin="round"/>'
            )
    parts.append("</g>\n</svg>")
    return "\n".join(parts) + "\n"
