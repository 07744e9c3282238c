"""Curves in and out of the CLI's formats (JSON and CSV here; GeoJSON, SVG and DXF in their own
modules, loaded when used), and atomic file writes."""

from __future__ import annotations

import csv
import io
import json
import numbers
import os
import tempfile
from dataclasses import dataclass, field

from ._native import InputError


@dataclass
class Curve:
    points: list  # or an (n, 2) array
    closed: bool
    extra: dict = field(default_factory=dict)  # other members of a JSON curve object, kept as they are
    where: str | None = None  # how errors name it ("feature 3: Polygon ring 1"); None: "curve i"


@dataclass
class Document:
    curves: list[Curve]
    form: str  # "points" (a bare list), "object" (one curve object) or "list" (many)


def _point(value, where: str):
    if (isinstance(value, (list, tuple)) and len(value) == 2
            and all(isinstance(c, numbers.Real) and not isinstance(c, bool) for c in value)):
        return [float(value[0]), float(value[1])]
    raise InputError(f"{where} must be [x, y] with two numbers, got {json.dumps(value)[:60]}")


def _points(value, where: str) -> list:
    if not isinstance(value, list):
        raise InputError(f"{where}: points must be a list of [x, y], got {type(value).__name__}")
    return [_point(p, f"{where}: point {i}") for i, p in enumerate(value)]


def _curve(obj, where: str, default_closed: bool) -> Curve:
    if not isinstance(obj, dict) or "points" not in obj:
        raise InputError(f"{where} must be an object with \"points\"")
    closed = obj.get("closed", default_closed)
    if not isinstance(closed, bool):
        raise InputError(f"{where}: \"closed\" must be true or false, got {json.dumps(closed)}")
    extra = {k: v for k, v in obj.items() if k not in ("points", "closed")}
    return Curve(_points(obj["points"], where), closed, extra)


def _reject_constant(name):
    raise InputError(f"JSON: {name} is not a number circlecut accepts")


def read_json(text: str, default_closed: bool) -> Document:
    try:
        data = json.loads(text, parse_constant=_reject_constant)
    except json.JSONDecodeError as exc:
        raise InputError(f"JSON: {exc.msg} at line {exc.lineno} column {exc.colno}") from None
    if isinstance(data, dict):
        return Document([_curve(data, "curve", default_closed)], "object")
    if isinstance(data, list) and data and all(isinstance(item, dict) for item in data):
        return Document([_curve(c, f"curve {i}", default_closed) for i, c in enumerate(data)], "list")
    if isinstance(data, list):
        return Document([Curve(_points(data, "curve"), default_closed)], "points")
    raise InputError(f"JSON: expected a list of [x, y], a curve object or a list of them, got {type(data).__name__}")


def write_json(doc: Document) -> str:
    objects = [{"points": c.points, "closed": c.closed, **c.extra} for c in doc.curves]
    # repr(float) is the shortest text that reads back to the same float.
    body = objects if doc.form == "list" else objects[0]
    return json.dumps(body, separators=(",", ":"), allow_nan=False) + "\n"


def read_csv(text: str, default_closed: bool) -> Document:
    curves, current = [], []
    for number, line in enumerate(text.splitlines(), start=1):
        cells = [c.strip() for c in next(csv.reader([line]))] if line.strip() else []
        if not cells:
            if current:
                curves.append(Curve(current, default_closed))
                current = []
            continue
        if [c.lower() for c in cells] == ["x", "y"] and not current:
            continue
        try:
            if len(cells) != 2:
                raise ValueError
            current.append([float(cells[0]), float(cells[1])])
        except ValueError:
            raise InputError(f"CSV line {number}: expected x,y with two numbers, got {line.strip()[:60]!r}") from None
    if current:
        curves.append(Curve(current, default_closed))
    if not curves:
        raise InputError("CSV: no points")
    return Document(curves, "list" if len(curves) > 1 else "points")


def write_csv(doc: Document) -> str:
    out = io.StringIO()
    for i, curve in enumerate(doc.curves):
        if i:
            out.write("\n")
        for x, y in curve.points:
            out.write(f"{x!r},{y!r}\n")
    return out.getvalue()


READERS = {"json": read_json, "csv": read_csv}
WRITERS = {"json": write_json, "csv": write_csv}
FORMATS = ("json", "csv", "geojson", "svg", "dxf")


class _Plain:
    """A JSON or CSV document: its curves, written back in the same form."""

    def __init__(self, doc: Document, writer):
        self.curves, self._doc, self._writer = doc.curves, doc, writer

    def text(self) -> str:
        for curve in self.curves:
            curve.points = [list(map(float, p)) for p in curve.points]
        return self._writer(self._doc)


class _Drawing:
    """A DXF drawing read for its polylines (written back as a new drawing of them)."""

    def __init__(self, curves):
        self.curves = curves

    def text(self) -> str:
        from .dxf import write

        return write(self.curves)


def load(fmt: str, text: str, default_closed: bool = True, flatten_tolerance: float | None = None):
    """The document in ``text``: an object with ``curves`` (``Curve`` objects to smooth in place) and
    ``text()``, the document written back in its own format with their current points."""
    if fmt in READERS:
        return _Plain(READERS[fmt](text, default_closed), WRITERS[fmt])
    if fmt == "geojson":
        from .geojson import GeoDocument

        return GeoDocument(text)
    if fmt == "svg":
        from .svgdoc import SvgDocument

        return SvgDocument(text, flatten_tolerance)
    if fmt == "dxf":
        from .dxf import read

        return _Drawing(read(text))
    raise InputError(f"unknown format {fmt!r} (known: {', '.join(FORMATS)})")


def render(fmt: str, curves) -> str:
    """The curves as a new document of format ``fmt``."""
    if fmt in WRITERS:
        plain = [Curve([list(map(float, p)) for p in c.points], c.closed, c.extra) for c in curves]
        return WRITERS[fmt](Document(plain, "list" if len(plain) != 1 or fmt == "csv" else "object"))
    if fmt == "geojson":
        from .geojson import fresh

        return fresh(curves)
    if fmt == "svg":
        from .svgdoc import fresh

        return fresh(curves)
    if fmt == "dxf":
        from .dxf import write

        return write(curves)
    raise InputError(f"unknown format {fmt!r} (known: {', '.join(FORMATS)})")


def format_of(path: str | None, given: str | None, fallback: str = "json") -> str:
    """The format named by ``--from``/``--to``, else by the file's extension, else ``fallback``."""
    if given:
        return given
    if path and path != "-":
        ext = os.path.splitext(path)[1].lower().lstrip(".")
        if ext in FORMATS:
            return ext
        raise InputError(f"cannot tell the format of {path!r} from its extension "
                         f"(use {', '.join('.' + f for f in FORMATS)}, or --from/--to)")
    return fallback


def write_atomic(path: str, text: str) -> None:
    """Writes ``text`` to ``path`` through a temporary file in the same folder and a rename, so that a
    reader never sees a partial file and a failure leaves any existing file untouched."""
    folder = os.path.dirname(os.path.abspath(path))
    try:
        fd, tmp = tempfile.mkstemp(prefix=".circlecut-", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise InputError(f"cannot write {path}: {exc.strerror}") from None
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, _mode_for(path))
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def _mode_for(path: str) -> int:
    try:
        return os.stat(path).st_mode & 0o777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask
