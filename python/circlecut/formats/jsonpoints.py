"""JSON curves: a list of ``[x, y]`` (one curve), a curve object ``{"points": [...], "closed": true,
...}`` (other members kept), or a list of curve objects; written back in the same shape.

>>> doc = read('{"points": [[0, 0], [4, 0], [1, 3]], "name": "tri"}')
>>> doc.curves[0].closed, doc.curves[0].extra
(True, {'name': 'tri'})
"""

from __future__ import annotations

import json
import numbers
from collections.abc import Iterator
from typing import Any

import numpy as np

from ..document import Curve, Document
from ..errors import FormatError
from .files import parse_json


class JsonDocument(Document):
    format = "json"

    def __init__(self, curves: list[Curve], form: str):
        super().__init__(curves)
        self.form = form  # "points" (a bare list), "object" (one curve object) or "list" (many)

    def write(self) -> str:
        return "".join(_chunks(self.curves, self.form))

    def chunks(self) -> Iterator[str]:
        return _chunks(self.curves, self.form)


def _point(value: Any, where: str) -> list[float]:
    if (
        isinstance(value, list)
        and len(value) == 2
        and all(isinstance(c, numbers.Real) and not isinstance(c, bool) for c in value)
    ):
        try:
            point = [float(value[0]), float(value[1])]
        except OverflowError:
            raise FormatError(f"{where}: a coordinate is too large for a float64") from None
        return point
    raise FormatError(f"{where} must be [x, y] with two numbers, got {json.dumps(value)[:60]}")


#: What a JSON number parses to (bools are ints in Python, and are not numbers here).
_NUMBERS = (int, float)


def _points(value: Any, where: str) -> Any:
    if not isinstance(value, list):
        raise FormatError(f"{where}: points must be a list of [x, y], got {type(value).__name__}")
    # Parsed JSON holds exactly int, float, bool, str, None, list and dict, so exact type tests
    # suffice; the array is made by numpy in one pass. Anything else takes the point-by-point path,
    # which names the point at fault.
    if all(type(p) is list and len(p) == 2 and type(p[0]) in _NUMBERS and type(p[1]) in _NUMBERS for p in value):
        try:
            return np.array(value, dtype=np.float64).reshape(-1, 2)
        except OverflowError:
            pass
    return [_point(p, f"{where}: point {i}") for i, p in enumerate(value)]


def _curve(obj: Any, where: str, default_closed: bool) -> Curve:
    if not isinstance(obj, dict) or "points" not in obj:
        raise FormatError(f'{where} must be an object with "points"')
    closed = obj.get("closed", default_closed)
    if not isinstance(closed, bool):
        raise FormatError(f'{where}: "closed" must be true or false, got {json.dumps(closed)[:40]}')
    extra = {k: v for k, v in obj.items() if k not in ("points", "closed")}
    return Curve(_points(obj["points"], where), closed, extra)


def read(text: str, default_closed: bool = True) -> JsonDocument:
    data = parse_json(text, "JSON")
    if isinstance(data, dict):
        return JsonDocument([_curve(data, "curve", default_closed)], "object")
    if isinstance(data, list) and data and all(isinstance(item, dict) for item in data):
        return JsonDocument([_curve(c, f"curve {i}", default_closed) for i, c in enumerate(data)], "list")
    if isinstance(data, list):
        return JsonDocument([Curve(_points(data, "curve"), default_closed)], "points")
    raise FormatError(f"JSON: expected a list of [x, y], a curve object or a list of them, got {type(data).__name__}")


def _coordinates(points: Any) -> list[list[float]]:
    array = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if not np.isfinite(array).all():
        raise FormatError("JSON: a point is not finite, and JSON has no number for it")
    return array.tolist()


#: Curves, and points of one curve, per piece of text: a piece takes a fraction of a second, so
#: that Ctrl-C is answered while a large document is written.
CURVES_PER_CHUNK = 1000
POINTS_PER_CHUNK = 100_000


def _compact(value: Any) -> str:
    # repr(float) is the shortest text that reads back to the same float.
    return json.dumps(value, separators=(",", ":"), allow_nan=False)


def _points_text(points: Any) -> Iterator[str]:
    """A curve's points as a JSON list, in pieces."""
    array = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    yield "["
    for start in range(0, len(array), POINTS_PER_CHUNK):
        yield ("," if start else "") + _compact(_coordinates(array[start : start + POINTS_PER_CHUNK]))[1:-1]
    yield "]"


def _object_text(curve: Curve) -> Iterator[str]:
    yield '{"points":'
    yield from _points_text(curve.points)
    yield "," + _compact({"closed": curve.closed, **curve.extra})[1:]


def _chunks(curves: list[Curve], form: str) -> Iterator[str]:
    """The text of ``json.dumps`` of the curves (compact), in pieces of about a fraction of a second."""
    if form == "points" and len(curves) == 1:
        yield from _points_text(curves[0].points)
    elif form in ("list", "points"):
        yield "["
        for start in range(0, len(curves), CURVES_PER_CHUNK):
            block = curves[start : start + CURVES_PER_CHUNK]
            if any(len(c.points) > POINTS_PER_CHUNK for c in block):
                for k, curve in enumerate(block):
                    yield "," if start + k else ""
                    yield from _object_text(curve)
                continue
            objects = [{"points": _coordinates(c.points), "closed": c.closed, **c.extra} for c in block]
            yield ("," if start else "") + _compact(objects)[1:-1]
        yield "]"
    else:
        yield from _object_text(curves[0])
    yield "\n"


def write_curves(curves: list[Curve]) -> str:
    """The curves as JSON: one curve object, or a list of them."""
    return "".join(write_curves_chunks(curves))


def write_curves_chunks(curves: list[Curve]) -> Iterator[str]:
    """``write_curves(curves)`` in pieces."""
    return _chunks(curves, "list" if len(curves) != 1 else "object")
