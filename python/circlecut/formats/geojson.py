"""GeoJSON (RFC 7946) in and out, with orjson when it is installed (the ``json`` extra), else the
standard library's json (``files.parse_json``, ``files.dump_json``).

LineString and MultiLineString are open curves; the rings of Polygon and MultiPolygon (holes too) are
closed ones: their repeated closing position is dropped when read and restored when written, so
every ring stays closed and keeps its orientation. Everything else of the document (properties, ids,
bbox, foreign members) is kept as it is; Points pass through. Nothing of circlecut's is written into
the document.

>>> doc = read({"type": "LineString", "coordinates": [[0, 0], [1, 1], [2, 0]]})
>>> doc.curves[0].closed, doc.curves[0].where
(False, 'geometry: LineString')
"""

from __future__ import annotations

import copy
import json
import numbers
from collections.abc import Iterator
from typing import Any

import numpy as np

from ..document import Curve, Document
from ..errors import FormatError
from . import wkt
from .files import dump_json, parse_json, plain_positions

_CURVES = {"LineString": (1, False), "MultiLineString": (2, False), "Polygon": (2, True), "MultiPolygon": (3, True)}
_PASSED = ("Point", "MultiPoint")


#: Features per piece of written text (``GeoJsonDocument.chunks``).
FEATURES_PER_CHUNK = 500


class _CurvePlace:
    """Where a curve's positions go back into the document."""

    __slots__ = ("index",)

    def __init__(self, index: int):
        self.index = index


class GeoDocument(Document):
    """A GeoJSON document: its ``curves`` and ``result()``, the document (a new object) with the
    curves' current points; ``write()`` its text."""

    format = "geojson"
    shares_borders = True

    def __init__(self, data: Any):
        owned = isinstance(data, (str, bytes))
        if owned:
            data = parse_json(data, "GeoJSON")
        curves: list[Curve] = []
        # Read from text, the document holds only what JSON holds: orjson may write it.
        self._from_text = owned
        try:
            self._skeleton = _document(data, curves, owned)
        except RecursionError:
            raise FormatError("GeoJSON: nested too deeply to read") from None
        super().__init__(curves)

    def _position_array(self, index: int) -> np.ndarray:
        """A curve's positions as written: a closed one's first again at its end."""
        curve = self.curves[index]
        points = np.ascontiguousarray(curve.points, dtype=np.float64).reshape(-1, 2)
        if not np.isfinite(points).all():
            raise FormatError(f"{curve.where}: a point is not finite, and GeoJSON has no number for it")
        return np.vstack([points, points[:1]]) if curve.closed and len(points) else points

    def _positions(self, index: int) -> list[list[float]]:
        positions: list[list[float]] = self._position_array(index).tolist()
        return positions

    def result(self) -> Any:
        """The document as Python objects, the curves' current points in place."""
        return _filled(self._skeleton, self._positions)

    def write(self) -> str:
        return "".join(self.chunks())

    def chunks(self) -> Iterator[str]:
        """The text in pieces of ``FEATURES_PER_CHUNK`` features (a FeatureCollection), so that Ctrl-C
        is answered while a large map is written; the pieces join to the text of the whole."""

        def fill(value: Any) -> Any:
            if isinstance(value, _CurvePlace):
                return self._position_array(value.index)
            raise TypeError(f"{type(value).__name__} is not JSON")

        def dump(value: Any) -> str:
            return dump_json(value, fill, fast=self._from_text)

        skeleton = self._skeleton
        features = skeleton.get("features") if isinstance(skeleton, dict) else None
        if not isinstance(features, list) or len(features) <= FEATURES_PER_CHUNK:
            yield dump(skeleton) + "\n"
            return
        for k, (key, value) in enumerate(skeleton.items()):
            yield ("," if k else "{") + dump_json(key) + ":"
            if key != "features":
                yield dump(value)
                continue
            for start in range(0, len(features), FEATURES_PER_CHUNK):
                yield ("," if start else "[") + dump(features[start : start + FEATURES_PER_CHUNK])[1:-1]
            yield "]"
        yield "}\n"

    def convert(self, fmt: str) -> str | None:
        return self.wkt() if fmt == "wkt" else None

    def wkt(self) -> str:
        """One WKT geometry per feature (or the document's geometry), each polygon with its holes,
        a ring or line with arcs in the curved types (``formats.wkt``)."""
        skeleton = self._skeleton
        if skeleton.get("type") == "FeatureCollection":
            geometries = [feature["geometry"] for feature in skeleton["features"]]
        else:
            geometries = [skeleton["geometry"] if skeleton.get("type") == "Feature" else skeleton]
        lines = []
        for i, geometry in enumerate(geometries):
            try:
                lines.append(wkt.geometry_text(geometry, lambda place: wkt.curve_part(self.curves[place.index])))
            except FormatError as exc:
                where = f"feature {i}" if skeleton.get("type") == "FeatureCollection" else "geometry"
                raise FormatError(f"{where}: {str(exc).removeprefix('WKT: ')}") from None
        return "\n".join(lines) + "\n"


def _filled(value: Any, positions: Any) -> Any:
    """A copy of the skeleton with every slot filled: containers copied, everything else shared
    (the skeleton's own values are already copies of the caller's)."""
    if isinstance(value, _CurvePlace):
        return positions(value.index)
    if isinstance(value, dict):
        return {k: _filled(v, positions) for k, v in value.items()}
    if isinstance(value, list):
        return [_filled(v, positions) for v in value]
    return value


def read(data: Any) -> GeoDocument:
    """A GeoJSON document (text, or the parsed object, which is not changed)."""
    return GeoDocument(data)


def _document(document: Any, curves: list[Curve], owned: bool) -> Any:
    if not isinstance(document, dict) or not isinstance(document.get("type"), str):
        raise FormatError('GeoJSON: the document must be an object with a "type" string')
    kind = document["type"]
    if kind == "FeatureCollection":
        features = document.get("features")
        if not isinstance(features, list):
            raise FormatError('GeoJSON: a FeatureCollection needs "features"')
        rest = _kept({k: v for k, v in document.items() if k != "features"}, owned)
        return {**rest, "features": [_feature(f, curves, f"feature {i}", owned) for i, f in enumerate(features)]}
    if kind == "Feature":
        return _feature(document, curves, "feature", owned)
    return _geometry(document, curves, "geometry", owned)


def _kept(value: Any, owned: bool) -> Any:
    """The caller's own values are copied once, so that results never share them with the input."""
    return value if owned else copy.deepcopy(value)


def _feature(feature: Any, curves: list[Curve], where: str, owned: bool) -> Any:
    if not isinstance(feature, dict) or feature.get("type") != "Feature":
        raise FormatError(f'{where}: expected an object of type "Feature"')
    out = _kept({k: v for k, v in feature.items() if k != "geometry"}, owned)
    out["geometry"] = _geometry(feature.get("geometry"), curves, where, owned)
    return out


def _geometry(geometry: Any, curves: list[Curve], where: str, owned: bool) -> Any:
    if geometry is None:
        return None
    if not isinstance(geometry, dict) or not isinstance(geometry.get("type"), str):
        raise FormatError(f'{where}: a geometry must be an object with a "type" string')
    kind = geometry["type"]
    if kind in _PASSED:
        return _kept(geometry, owned)
    out = _kept({k: v for k, v in geometry.items() if k not in ("coordinates", "geometries")}, owned)
    if kind == "GeometryCollection":
        parts = geometry.get("geometries")
        if not isinstance(parts, list):
            raise FormatError(f'{where}: a GeometryCollection needs "geometries"')
        out["geometries"] = [_geometry(g, curves, f"{where}: geometry {i}", owned) for i, g in enumerate(parts)]
        return out
    if kind not in _CURVES:
        raise FormatError(f"{where}: unknown geometry type {json.dumps(kind)[:40]}")
    depth, closed = _CURVES[kind]
    group = _next_group(curves)
    label = f"{where}: {kind}"

    def walk(value: Any, level: int, label: str) -> Any:
        if not isinstance(value, list):
            raise FormatError(f"{label}: coordinates must be nested arrays")
        if level == 1:
            return _curve(value, closed, label, curves, group)
        part = {2: "ring" if closed else "line", 3: "polygon"}[level]
        return [walk(v, level - 1, f"{label} {part} {i}") for i, v in enumerate(value)]

    out["coordinates"] = walk(geometry.get("coordinates"), depth, label)
    return out


def _next_group(curves: list[Curve]) -> int:
    """A new group number (one after the last curve's): the rings of one geometry may not cross one
    another."""
    last = curves[-1].group if curves else None
    return 0 if last is None else last + 1


def _curve(positions: list[Any], closed: bool, where: str, curves: list[Curve], group: int) -> _CurvePlace:
    for i, p in enumerate(() if plain_positions(positions) else positions):
        if not (isinstance(p, list) and all(isinstance(c, numbers.Real) and not isinstance(c, bool) for c in p)):
            raise FormatError(f"{where}: position {i} must be an array of numbers, got {json.dumps(p)[:40]}")
        if len(p) != 2:
            raise FormatError(
                f"{where}: position {i} has {len(p)} coordinates; circlecut smooths 2-D curves "
                "(drop the elevation first)"
            )
    if closed:
        if len(positions) < 4:
            raise FormatError(
                f"{where}: a ring needs at least 4 positions (the last repeating the first), got {len(positions)}"
            )
        if positions[0] != positions[-1]:
            raise FormatError(f"{where}: a ring must end at its first position")
        positions = positions[:-1]
    elif len(positions) < 2:
        raise FormatError(f"{where}: a line needs at least 2 positions, got {len(positions)}")
    try:
        points = np.array(positions, dtype=np.float64)
    except OverflowError:
        raise FormatError(f"{where}: a coordinate is too large for a float64") from None
    curves.append(Curve(points, closed, where=where, group=group))
    return _CurvePlace(len(curves) - 1)


def write_curves(curves: list[Curve]) -> str:
    """A FeatureCollection of the curves: closed ones as Polygons, open ones as LineStrings."""
    features = []
    for curve in curves:
        points = np.ascontiguousarray(curve.points, dtype=np.float64).reshape(-1, 2)
        if not np.isfinite(points).all():
            raise FormatError(f"{curve.where}: a point is not finite, and GeoJSON has no number for it")
        geometry = (
            {"type": "Polygon", "coordinates": [np.vstack([points, points[:1]])]}
            if curve.closed
            else {"type": "LineString", "coordinates": points}
        )
        features.append({"type": "Feature", "properties": {}, "geometry": geometry})
    return dump_json({"type": "FeatureCollection", "features": features}) + "\n"
