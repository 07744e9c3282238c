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

from ._api import _resolve, subdivide_many
from ._native import InputError
from ._scheme import DEFAULT_MAX_POINTS

_CURVES = {"LineString": (1, False), "MultiLineString": (2, False), "Polygon": (2, True), "MultiPolygon": (3, True)}


class _Batch:
    """The curves of a document, where each one goes back, and whether it closes again."""

    def __init__(self):
        self.curves, self.closed, self.slots = [], [], []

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


def smooth(document, scheme="lian4", levels: int = 1, *, keep_ends: bool = True,
           max_points: int = DEFAULT_MAX_POINTS, threads: int | None = None, **params) -> dict:
    """The document with every curve subdivided (a new object; the input is not changed). ``document``
    is a GeoJSON object or its text. Bad GeoJSON raises ``InputError`` naming the feature and the problem."""
    if isinstance(document, (str, bytes)):
        try:
            document = json.loads(document)
        except json.JSONDecodeError as exc:
            raise InputError(f"GeoJSON: {exc.msg} at line {exc.lineno} column {exc.colno}") from None
    chosen = _resolve(scheme, params)
    batch = _Batch()
    out = _document(document, batch)
    if batch.curves:
        try:
            coords, offsets = subdivide_many(batch.curves, None, chosen, levels, closed=np.array(batch.closed),
                                             keep_ends=keep_ends, max_points=max_points, threads=threads)
        except InputError as exc:
            message = str(exc)
            if message.startswith("curve "):
                index, _, rest = message[len("curve "):].partition(": ")
                if index.isdigit():
                    message = f"{batch.slots[int(index)][3]}: {rest}"
            raise InputError(message) from None
        for i, (container, key, closed, _) in enumerate(batch.slots):
            result = coords[offsets[i]:offsets[i + 1]].tolist()
            container[key] = result + result[:1] if closed else result
    return _unwrap(out)
