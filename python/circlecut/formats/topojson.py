"""TopoJSON in and out, with the standard library's json only.

A TopoJSON topology already holds the arc graph that keeps shared borders shared: each arc is one
curve to smooth, once, whatever the number of rings and lines that use it. An arc that closes on
itself and touches no other arc (an island, an enclave) is a closed curve; every other arc is open and
keeps its end points, the nodes where it meets other arcs. Quantized topologies (with a
``transform``) are decoded; the result is written unquantized (smoothed points are not on the
quantization grid), everything else of the document as it was.

With ``topology=False`` every ring and line is a curve of its own instead, smoothed alone, and
written back as an arc of its own.

>>> doc = read('{"type": "Topology", "arcs": [[[0, 0], [4, 0], [1, 3], [0, 0]]], '
...            '"objects": {"a": {"type": "Polygon", "arcs": [[0]]}}}')
>>> [(c.closed, len(c.points), c.where) for c in doc.curves]
[(True, 3, 'arc 0 (a: Polygon ring 0)')]
"""

from __future__ import annotations

import copy
import json
import numbers
from collections.abc import Callable
from typing import Any

import numpy as np

from ..arcs import joined
from ..document import Curve, Document
from ..errors import FormatError
from . import wkt
from .files import dump_json, parse_json, plain_positions

_RINGS = {"LineString": 0, "MultiLineString": 1, "Polygon": 1, "MultiPolygon": 2}
_POLYGONAL = ("Polygon", "MultiPolygon")


class TopoDocument(Document):
    """A TopoJSON topology: its ``curves`` (its arcs, or with ``topology=False`` its rings and lines)
    and ``write()``, the topology with the curves' current points."""

    format = "topojson"

    def __init__(self, data: Any, topology: bool = True):
        owned = isinstance(data, (str, bytes))
        if owned:
            data = parse_json(data, "TopoJSON")
        if not isinstance(data, dict) or data.get("type") != "Topology":
            raise FormatError('TopoJSON: the document must be an object of type "Topology"')
        self._data = data if owned else copy.deepcopy(data)
        # Read from text, the document holds only what JSON holds: orjson may write it.
        self._from_text = owned
        self._topology = topology
        self._arcs = _decode_arcs(self._data)
        objects = self._data.get("objects")
        if not isinstance(objects, dict):
            raise FormatError('TopoJSON: a Topology needs "objects"')
        # Every geometry that uses arcs: (the geometry, its rings' or lines' arc lists, where, polygonal).
        self._parts: list[tuple[dict[str, Any], list[list[int]], str, bool]] = []
        try:
            for name, geometry in objects.items():
                self._walk(geometry, str(name))
        except RecursionError:
            raise FormatError("TopoJSON: nested too deeply to read") from None
        super().__init__(self._arc_curves() if topology else self._ring_curves())

    def _walk(self, geometry: Any, where: str) -> None:
        if not isinstance(geometry, dict):
            raise FormatError(f"{where}: a geometry must be an object")
        kind = geometry.get("type")
        if kind is None:
            return
        if not isinstance(kind, str):
            raise FormatError(f'{where}: a geometry\'s "type" must be a string')
        if kind == "GeometryCollection":
            parts = geometry.get("geometries")
            if not isinstance(parts, list):
                raise FormatError(f'{where}: a GeometryCollection needs "geometries"')
            for i, part in enumerate(parts):
                self._walk(part, f"{where} {i}")
            return
        if kind in ("Point", "MultiPoint"):
            return
        if kind not in _RINGS:
            raise FormatError(f"{where}: unknown geometry type {json.dumps(kind)[:40]}")
        arcs = geometry.get("arcs")
        depth = _RINGS[kind]
        rings = _ring_lists(arcs, depth, f"{where}: {kind}")
        polygonal = kind in _POLYGONAL
        part = "ring" if polygonal else "line"
        for k, ring in enumerate(rings):
            for index in ring:
                if not -len(self._arcs) <= index < len(self._arcs):
                    raise FormatError(f"{where}: {kind} {part} {k}: arc index {index} is not an arc of the topology")
        self._parts.append((geometry, rings, f"{where}: {kind}", polygonal))

    def _arc_uses(self) -> tuple[list[str | None], np.ndarray, np.ndarray]:
        """Per arc: the first ring or line that uses it, whether only rings use it, and the number
        of arc ends at its end points (its own included)."""
        first: list[str | None] = [None] * len(self._arcs)
        only_rings = np.ones(len(self._arcs), dtype=bool)
        for _, rings, where, polygonal in self._parts:
            part = "ring" if polygonal else "line"
            for k, ring in enumerate(rings):
                for index in ring:
                    arc = index if index >= 0 else ~index
                    if first[arc] is None:
                        first[arc] = f"{where} {part} {k}"
                    only_rings[arc] &= polygonal
        ends: dict[tuple[float, float], int] = {}
        for points in self._arcs:
            for point in (points[0], points[-1]):
                key = (float(point[0]), float(point[1]))
                ends[key] = ends.get(key, 0) + 1
        shared = np.array([ends[(float(a[0][0]), float(a[0][1]))] for a in self._arcs], dtype=np.int64)
        return first, only_rings, shared

    def _arc_curves(self) -> list[Curve]:
        first, only_rings, ends = self._arc_uses()
        curves = []
        for i, arc in enumerate(self._arcs):
            # A loop that no other arc touches: an island or enclave, smoothed round.
            loop = len(arc) >= 4 and np.array_equal(arc[0], arc[-1]) and ends[i] == 2 and bool(only_rings[i])
            points = arc[:-1] if loop else arc
            label = f"arc {i}" + (f" ({first[i]})" if first[i] else "")
            # The arcs are one planar graph: smoothed, none may cross another (nor close a ring up).
            curves.append(Curve(points.copy(), loop, where=label, group=0))
        return curves

    def _ring_curves(self) -> list[Curve]:
        curves = []
        for group, (_, rings, where, polygonal) in enumerate(self._parts):
            part = "ring" if polygonal else "line"
            for k, ring in enumerate(rings):
                points = self._stitch(ring)
                closed = polygonal and len(points) >= 4 and np.array_equal(points[0], points[-1])
                curves.append(
                    Curve(points[:-1] if closed else points, bool(closed), where=f"{where} {part} {k}", group=group)
                )
        return curves

    def _stitch(self, ring: list[int], arcs: list[np.ndarray] | None = None) -> np.ndarray:
        """The positions of a ring or line: its arcs end to end, each junction once."""
        arcs = self._arcs if arcs is None else arcs
        pieces = [arcs[i] if i >= 0 else arcs[~i][::-1] for i in ring]
        if not pieces:
            return np.zeros((0, 2))
        return np.vstack([pieces[0]] + [p[1:] for p in pieces[1:]])

    def smoothed_arcs(self) -> list[np.ndarray]:
        """The arcs with the curves' current points (topology mode)."""
        out = []
        for curve in self.curves:
            points = np.asarray(curve.points, dtype=np.float64).reshape(-1, 2)
            out.append(np.vstack([points, points[:1]]) if curve.closed else points)
        return out

    def write(self) -> str:
        data = dict(self._data)
        data.pop("transform", None)
        data.pop("bbox", None)
        if self._topology:
            arcs = self.smoothed_arcs()
            objects = copy.deepcopy(self._data["objects"])
        else:
            arcs, objects = self._arcs_per_ring()
        for points in arcs:
            if not np.isfinite(points).all():
                raise FormatError("TopoJSON: a point is not finite, and JSON has no number for it")
        data["arcs"] = [np.ascontiguousarray(a, dtype=np.float64) for a in arcs]
        data["objects"] = objects
        if self._data.get("transform"):
            _decode_points(objects, self._data["transform"])
        return dump_json(data, fast=self._from_text) + "\n"

    def _arcs_per_ring(self) -> tuple[list[np.ndarray], Any]:
        """Every ring and line its own new arc (topology=False)."""
        arcs: list[np.ndarray] = []
        curves = iter(self.curves)
        replaced: dict[int, Any] = {}
        for geometry, rings, _, _ in self._parts:
            new_rings = []
            for _ in rings:
                curve = next(curves)
                points = np.asarray(curve.points, dtype=np.float64).reshape(-1, 2)
                arcs.append(np.vstack([points, points[:1]]) if curve.closed else points)
                new_rings.append([len(arcs) - 1])
            replaced[id(geometry)] = _nest(new_rings, geometry)
        objects = _copy_replacing(self._data["objects"], replaced)
        return arcs, objects

    def convert(self, fmt: str) -> str | None:
        if fmt == "wkt":
            return self.wkt()
        return self.geojson() if fmt == "geojson" else None

    def _geometry_parts(self) -> dict[int, list[wkt.Part]]:
        """Per geometry (by ``id``), its rings and lines as WKT parts: in topology mode each made of
        its arcs' splines end to end, forward or reversed, so neighbours write the same arcs."""
        out: dict[int, list[wkt.Part]] = {}
        curves = iter(self.curves)
        arcs = self.smoothed_arcs() if self._topology else []
        splines = [curve.arcs for curve in self.curves] if self._topology else []
        for geometry, rings, _, polygonal in self._parts:
            parts: list[wkt.Part] = []
            for ring in rings:
                if not self._topology:
                    parts.append(wkt.curve_part(next(curves)))
                    continue
                points = self._stitch(ring, arcs)
                if polygonal and len(points) > 1 and np.array_equal(points[0], points[-1]):
                    points = points[:-1]
                spline = None
                if all(splines[i if i >= 0 else ~i] is not None for i in ring):
                    pieces = [splines[i] if i >= 0 else splines[~i].reversed() for i in ring]
                    spline = joined(pieces, polygonal)
                parts.append((spline, points, polygonal))
            out[id(geometry)] = parts
        return out

    def _as_geojson(self, coordinates: Callable[[Any, str], Any]) -> Callable[[Any], Any]:
        """A GeoJSON geometry of a topology's geometry: points decoded, collections member by
        member, a line's or polygon's coordinates as ``coordinates(geometry, kind)`` makes them."""
        transform = self._data.get("transform")

        def convert(geometry: Any) -> Any:
            if not isinstance(geometry, dict) or geometry.get("type") is None:
                return None
            kind = geometry["type"]
            if kind == "GeometryCollection":
                return {"type": kind, "geometries": [convert(g) for g in geometry["geometries"]]}
            if kind in ("Point", "MultiPoint"):
                points = copy.deepcopy(geometry.get("coordinates"))
                if transform:
                    points = _decoded_position(points, transform, kind == "MultiPoint")
                return {"type": kind, "coordinates": points}
            return {"type": kind, "coordinates": coordinates(geometry, kind)}

        return convert

    def wkt(self) -> str:
        """One WKT geometry per feature of the topology's objects (``formats.wkt``)."""
        parts = self._geometry_parts()
        as_geojson = self._as_geojson(lambda geometry, kind: _nest_positions(parts[id(geometry)], geometry))
        lines = []
        for i, geometry in enumerate(_object_geometries(self._data["objects"])):
            try:
                lines.append(wkt.geometry_text(as_geojson(geometry), lambda part: part))
            except FormatError as exc:
                raise FormatError(f"geometry {i}: {str(exc).removeprefix('WKT: ')}") from None
        return "\n".join(lines) + "\n"

    def geojson(self) -> str:
        """The topology's objects as one GeoJSON FeatureCollection (each object's geometries)."""
        arcs = self.smoothed_arcs() if self._topology else None
        curves = iter(self.curves) if not self._topology else None
        features = []

        def rings_of(rings: list[list[int]], polygon: bool) -> list[list[list[float]]]:
            out = []
            for ring in rings:
                if curves is not None:
                    curve = next(curves)
                    points = np.asarray(curve.points, dtype=np.float64).reshape(-1, 2)
                    points = np.vstack([points, points[:1]]) if curve.closed else points
                else:
                    points = self._stitch(ring, arcs)
                positions = points.tolist()
                # A ring that quantisation collapsed keeps its place, padded with its first position
                # to the 4 GeoJSON asks for (as topojson-client does), so that readers accept it.
                while polygon and positions and len(positions) < 4:
                    positions.append(positions[0])
                out.append(positions)
            return out

        parts = {id(g): rings for g, rings, _, _ in self._parts}

        def coordinates(geometry: Any, kind: str) -> Any:
            flat = rings_of(parts[id(geometry)], kind in ("Polygon", "MultiPolygon"))
            return _nest_positions(flat, geometry)

        convert = self._as_geojson(coordinates)
        for geometry in _object_geometries(self._data["objects"]):
            feature: dict[str, Any] = {"type": "Feature", "properties": copy.deepcopy(geometry.get("properties", {}))}
            if "id" in geometry:
                feature["id"] = geometry["id"]
            feature["geometry"] = convert(geometry)
            features.append(feature)
        return dump_json({"type": "FeatureCollection", "features": features}, fast=self._from_text) + "\n"


def _object_geometries(objects: dict[str, Any]) -> list[dict[str, Any]]:
    """The features of every object: a GeometryCollection's members, or the object itself."""
    out: list[dict[str, Any]] = []
    for geometry in objects.values():
        if isinstance(geometry, dict) and geometry.get("type") == "GeometryCollection":
            out.extend(g for g in geometry.get("geometries", []) if isinstance(g, dict))
        elif isinstance(geometry, dict):
            out.append(geometry)
    return out


def _ring_lists(arcs: Any, depth: int, where: str) -> list[list[int]]:
    """The arc-index lists of a geometry's rings or lines, flattened out of their nesting."""

    def check(value: Any, level: int) -> list[list[int]]:
        if not isinstance(value, list):
            raise FormatError(f'{where}: "arcs" must be nested arrays of arc indices')
        if level == 0:
            if not value or not all(isinstance(i, int) and not isinstance(i, bool) for i in value):
                raise FormatError(f"{where}: a ring or line must list arc indices (whole numbers)")
            return [value]
        return [ring for item in value for ring in check(item, level - 1)]

    return check(arcs, depth)


def _nest(rings: list[list[int]], geometry: dict[str, Any]) -> dict[str, Any]:
    """``geometry`` with its arc lists replaced by ``rings`` in the same nesting."""
    out = dict(geometry)
    out["arcs"] = _nest_positions(rings, geometry)
    return out


def _nest_positions(flat: list[Any], geometry: dict[str, Any]) -> Any:
    """``flat`` (one entry per ring or line) nested as the geometry's arcs are."""
    kind = geometry["type"]
    if kind == "LineString":
        return flat[0]
    if kind in ("MultiLineString", "Polygon"):
        return flat
    out, start = [], 0
    for polygon in geometry["arcs"]:
        out.append(flat[start : start + len(polygon)])
        start += len(polygon)
    return out


def _copy_replacing(value: Any, replaced: dict[int, Any]) -> Any:
    if id(value) in replaced:
        return copy.deepcopy(replaced[id(value)])
    if isinstance(value, dict):
        return {k: _copy_replacing(v, replaced) for k, v in value.items()}
    if isinstance(value, list):
        return [_copy_replacing(v, replaced) for v in value]
    return value


def _decode_arcs(data: dict[str, Any]) -> list[np.ndarray]:
    """Every arc's positions as floats: delta-decoded and transformed when quantized."""
    arcs = data.get("arcs")
    if not isinstance(arcs, list):
        raise FormatError('TopoJSON: a Topology needs "arcs"')
    transform = data.get("transform")
    scale = translate = None
    if transform is not None:
        wrong = FormatError("TopoJSON: a transform needs two finite numbers for scale and for translate")
        try:
            scale = np.array(transform["scale"], dtype=np.float64)
            translate = np.array(transform["translate"], dtype=np.float64)
        except (KeyError, TypeError, ValueError, OverflowError):
            raise wrong from None
        if not (scale.shape == translate.shape == (2,) and np.isfinite(scale).all() and np.isfinite(translate).all()):
            raise wrong
    decoded = []
    for i, arc in enumerate(arcs):
        if not isinstance(arc, list) or len(arc) < 2:
            raise FormatError(f"TopoJSON: arc {i} must be an array of at least 2 positions")
        for k, p in enumerate(() if plain_positions(arc) else arc):
            if not (isinstance(p, list) and all(isinstance(c, numbers.Real) and not isinstance(c, bool) for c in p)):
                raise FormatError(f"TopoJSON: arc {i}: position {k} must be an array of numbers")
            if len(p) != 2:
                raise FormatError(
                    f"TopoJSON: arc {i}: position {k} has {len(p)} coordinates; circlecut smooths 2-D curves"
                )
        try:
            points = np.array(arc, dtype=np.float64)
        except OverflowError:
            raise FormatError(f"TopoJSON: arc {i}: a coordinate is too large for a float64") from None
        if scale is not None and translate is not None:
            points = np.cumsum(points, axis=0) * scale + translate
        if not np.isfinite(points).all():
            raise FormatError(f"TopoJSON: arc {i}: a coordinate is not finite")
        decoded.append(points)
    return decoded


def _decoded_position(coordinates: Any, transform: dict[str, Any], many: bool) -> Any:
    scale, translate = transform["scale"], transform["translate"]

    def one(p: Any) -> Any:
        return [p[0] * scale[0] + translate[0], p[1] * scale[1] + translate[1]] + list(p[2:])

    try:
        return [one(p) for p in coordinates] if many else one(coordinates)
    except (TypeError, IndexError):
        raise FormatError("TopoJSON: a Point's coordinates must be a position") from None


def _decode_points(objects: Any, transform: dict[str, Any]) -> None:
    """Points of a quantized topology, written unquantized like the arcs (in place)."""
    if isinstance(objects, dict):
        kind = objects.get("type")
        if kind in ("Point", "MultiPoint") and "coordinates" in objects:
            objects["coordinates"] = _decoded_position(objects["coordinates"], transform, kind == "MultiPoint")
            return
        for value in objects.values():
            if isinstance(value, (dict, list)):
                _decode_points(value, transform)
    elif isinstance(objects, list):
        for value in objects:
            _decode_points(value, transform)


def read(data: Any, topology: bool = True) -> TopoDocument:
    """A TopoJSON topology (text, or the parsed object, which is not changed)."""
    return TopoDocument(data, topology)


def write_curves(curves: list[Curve]) -> str:
    """A topology of the curves, each its own arc: closed ones as Polygons, open ones as LineStrings."""
    arcs, geometries = [], []
    for i, curve in enumerate(curves):
        points = np.asarray(curve.points, dtype=np.float64).reshape(-1, 2)
        if not np.isfinite(points).all():
            raise FormatError(f"{curve.where}: a point is not finite, and JSON has no number for it")
        arcs.append(np.ascontiguousarray(np.vstack([points, points[:1]]) if curve.closed else points))
        geometries.append({"type": "Polygon", "arcs": [[i]]} if curve.closed else {"type": "LineString", "arcs": [i]})
    topology = {
        "type": "Topology",
        "objects": {"curves": {"type": "GeometryCollection", "geometries": geometries}},
        "arcs": arcs,
    }
    return dump_json(topology) + "\n"
