"""GeoJSON (RFC 7946) in and out, with the standard library's json only.

LineString and MultiLineString are open curves; the rings of Polygon and MultiPolygon (holes too) are
closed ones: their repeated closing position is dropped before smoothing and restored after, so every
ring stays closed and keeps its orientation. Everything else of the document (properties, ids, bbox,
foreign members) is kept as it is; Points pass through. All curves of a document go to the native core
in one batch call.

>>> import circlecut.geojson
>>> line = {"type": "LineString", "coordinates": [[0, 0], [1, 1], [2, 0]]}
>>> len(circlecut.geojson.smooth(line, "chaikin", 2)["coordinates"])
12
"""

from __future__ import annotations

import copy
import json
import numbers

import numpy as np

from ._api import _resolve, smooth_curves
from ._io import Curve
from ._native import InputError
from ._scheme import DEFAULT_MAX_POINTS

_CURVES = {"LineString": (1, False), "MultiLineString": (2, False), "Polygon": (2, True), "MultiPolygon": (3, True)}


class _Batch:
    """The curves of a document, where each one goes back, and whether it closes again."""

    def __init__(self):
        self.curves, self.closed, self.slots = [], [], []

    def labelled(self) -> list[Curve]:
        return [Curve(points, closed, where=slot[3]) for points, closed, slot in zip(self.curves, self.closed, self.slots)]

    def add(self, positions, closed: bool, where: str, container: list, key: int):
        if not isinstance(positions, list):
            raise InputError(f"{where}: coordinates must be an array of positions")
        for i, p in enumerate(positions):
            if not (isinstance(p, list) and all(isinstance(c, numbers.Real) and not isinstance(c, bool) for c in p)):
                raise InputError(f"{where}: position {i} must be an array of numbers, got {json.dumps(p)[:40]}")
            if len(p) != 2:
                raise InputError(f"{where}: position {i} has {len(p)} coordinates; circlecut smooths 2-D curves "
                                 "(drop the elevation first)")
        if closed:
            if len(positions) < 4:
                raise InputError(f"{where}: a ring needs at least 4 positions (the last repeating the first), "
                                 f"got {len(positions)}")
            if positions[0] != positions[-1]:
                raise InputError(f"{where}: a ring must end at its first position")
            positions = positions[:-1]
        elif len(positions) < 2:
            raise InputError(f"{where}: a line needs at least 2 positions, got {len(positions)}")
        self.curves.append(np.asarray(positions, dtype=np.float64))
        self.closed.append(closed)
        self.slots.append((container, key, closed, where))


def _geometry(geometry, batch: _Batch, where: str):
    """A copy of ``geometry`` whose curves are registered in ``batch`` (filled in later)."""
    if geometry is None:
        return None
    if not isinstance(geometry, dict) or "type" not in geometry:
        raise InputError(f"{where}: a geometry must be an object with a \"type\"")
    kind = geometry["type"]
    out = dict(geometry)
    if kind in ("Point", "MultiPoint"):
        out["coordinates"] = copy.deepcopy(geometry.get("coordinates"))
        return out
    if kind == "GeometryCollection":
        parts = geometry.get("geometries")
        if not isinstance(parts, list):
            raise InputError(f"{where}: a GeometryCollection needs \"geometries\"")
        out["geometries"] = [_geometry(g, batch, f"{where}: geometry {i}") for i, g in enumerate(parts)]
        return out
    if kind not in _CURVES:
        raise InputError(f"{where}: unknown geometry type {json.dumps(kind)[:40]}")
    depth, closed = _CURVES[kind]
    coordinates = geometry.get("coordinates")

    def walk(value, level, label):
        if not isinstance(value, list):
            raise InputError(f"{label}: coordinates must be nested arrays")
        if level == 1:
            return value
        copies = [walk(v, level - 1, f"{label} {name(level)} {i}") for i, v in enumerate(value)]
        if level == 2:
            for i, positions in enumerate(copies):
                batch.add(positions, closed, f"{label} {name(level)} {i}", copies, i)
        return copies

    def name(level):
        return {2: "ring" if closed else "line", 3: "polygon"}[level]

    if depth == 1:
        holder = [coordinates]
        batch.add(coordinates, False, f"{where}: {kind}", holder, 0)
        out["coordinates"] = holder
        out["_circlecut_single"] = True
    else:
        out["coordinates"] = walk(coordinates, depth, f"{where}: {kind}")
    return out


def _document(document, batch: _Batch):
    if not isinstance(document, dict) or "type" not in document:
        raise InputError("GeoJSON: the document must be an object with a \"type\"")
    kind = document["type"]
    if kind == "FeatureCollection":
        features = document.get("features")
        if not isinstance(features, list):
            raise InputError("GeoJSON: a FeatureCollection needs \"features\"")
        return {**document, "features": [_feature(f, batch, f"feature {i}") for i, f in enumerate(features)]}
    if kind == "Feature":
        return _feature(document, batch, "feature")
    return _geometry(document, batch, "geometry")


def _feature(feature, batch: _Batch, where: str):
    if not isinstance(feature, dict) or feature.get("type") != "Feature":
        raise InputError(f"{where}: expected an object of type \"Feature\"")
    out = copy.deepcopy({k: v for k, v in feature.items() if k != "geometry"})
    out["geometry"] = _geometry(feature.get("geometry"), batch, where)
    return out


def _unwrap(value):
    """Undo the holder that single-curve geometries use while waiting for their result."""
    if isinstance(value, dict):
        if value.pop("_circlecut_single", False):
            value["coordinates"] = value["coordinates"][0]
        for v in value.values():
            if isinstance(v, (dict, list)):
                _unwrap(v)
    elif isinstance(value, list):
        for v in value:
            if isinstance(v, (dict, list)):
                _unwrap(v)
    return value


class GeoDocument:
    """A parsed GeoJSON document: its ``curves`` (to be smoothed in place) and ``result()``, the
    document with the curves' current points put back."""

    def __init__(self, document):
        if isinstance(document, (str, bytes)):
            try:
                document = json.loads(document)
            except json.JSONDecodeError as exc:
                raise InputError(f"GeoJSON: {exc.msg} at line {exc.lineno} column {exc.colno}") from None
        self._batch = _Batch()
        self._skeleton = _document(document, self._batch)
        self.curves = self._batch.labelled()

    def result(self) -> dict:
        # The slots point into the skeleton: fill them there, hand out a copy.
        for curve, (container, key, closed, _) in zip(self.curves, self._batch.slots):
            points = np.asarray(curve.points).tolist()
            container[key] = points + points[:1] if closed else points
        return _unwrap(copy.deepcopy(self._skeleton))

    def text(self) -> str:
        return json.dumps(self.result(), separators=(",", ":"), allow_nan=False) + "\n"


def fresh(curves) -> str:
    """A FeatureCollection of the curves: closed ones as Polygons, open ones as LineStrings."""
    features = []
    for curve in curves:
        points = np.asarray(curve.points).tolist()
        geometry = ({"type": "Polygon", "coordinates": [points + points[:1]]} if curve.closed
                    else {"type": "LineString", "coordinates": points})
        features.append({"type": "Feature", "properties": {}, "geometry": geometry})
    return json.dumps({"type": "FeatureCollection", "features": features}, separators=(",", ":"),
                      allow_nan=False) + "\n"


def smooth(document, scheme="lian4", levels: int | None = None, *, keep_ends: bool = True,
           max_points: int = DEFAULT_MAX_POINTS, threads: int | None = None, tolerance: float | None = None,
           max_segment: float | None = None, keep_corners: float | None = None, **params) -> dict:
    """The document with every curve subdivided (a new object; the input is not changed). ``document``
    is a GeoJSON object or its text; the options are those of ``circlecut.subdivide_many``. Bad GeoJSON
    raises ``InputError`` naming the feature and the problem."""
    chosen = _resolve(scheme, params)
    parsed = GeoDocument(document)
    smooth_curves(parsed.curves, chosen, levels, keep_ends=keep_ends, max_points=max_points, threads=threads,
                  tolerance=tolerance, max_segment=max_segment, keep_corners=keep_corners)
    return parsed.result()
