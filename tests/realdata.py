"""Public data for the tests, fetched from the npm registry the first time it is needed and cached
under out/data (never committed): Natural Earth's countries as TopoJSON (world-atlas), the US
Census Bureau's counties and states as TopoJSON (us-atlas), the bootstrap-icons SVG set, and the
Roboto font (roboto-fontface, read with fontTools).
Versions are pinned, so that every run measures the same data.

The decoding here is written for the tests, apart from circlecut's own readers: a test of a reader
must not prepare its input with that reader.
"""

from __future__ import annotations

import io
import json
import os
import shutil
import subprocess
import tarfile
import tempfile
from pathlib import Path

ROOT = Path(__file__).parents[1]
CACHE = ROOT / "out" / "data"
PACKAGES = {"world-atlas": "2.0.2", "us-atlas": "3.0.1", "bootstrap-icons": "1.13.2", "roboto-fontface": "0.10.0"}


def package(name: str) -> Path:
    """The unpacked npm package ``name`` (at its pinned version), fetched with ``npm pack`` once."""
    version = PACKAGES[name]
    target = CACHE / f"{name}-{version}"
    if target.exists():
        return target
    CACHE.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=CACHE) as work:
        subprocess.run(
            ["npm", "pack", f"{name}@{version}", "--silent", "--pack-destination", work],
            check=True,
            capture_output=True,
            timeout=600,
        )
        tarball = next(Path(work).glob("*.tgz"))
        unpacked = Path(work) / "unpacked"
        with tarfile.open(tarball) as archive:
            archive.extractall(unpacked, filter="data")
        try:
            os.replace(unpacked / "package", target)
        except OSError:
            if not target.exists():  # not another test process that fetched it first
                raise
    return target


def topology(resolution: str) -> dict:
    """world-atlas's countries at ``resolution`` ("110m", "50m") as parsed TopoJSON."""
    return json.loads((package("world-atlas") / f"countries-{resolution}.json").read_text())


def us_topology(name: str) -> dict:
    """us-atlas's ``name`` ("counties": 3,231 polygons, "states": 56) at 1:10m as parsed TopoJSON;
    the counties file holds the states and the nation too."""
    return json.loads((package("us-atlas") / f"{name}-10m.json").read_text())


def countries(resolution: str) -> dict:
    """world-atlas's countries as a GeoJSON FeatureCollection, decoded from its TopoJSON here."""
    return features(topology(resolution), "countries")


def us(name: str) -> dict:
    """us-atlas's counties or states as a GeoJSON FeatureCollection, decoded from its TopoJSON here.
    Rings that quantisation collapsed below 4 positions (a few islets) are dropped, as GeoJSON asks."""
    return features(us_topology(name), name)


def features(topo: dict, name: str) -> dict:
    """The polygons of object ``name`` of a quantised TopoJSON document as a GeoJSON FeatureCollection."""
    scale, translate = topo["transform"]["scale"], topo["transform"]["translate"]
    arcs = []
    for arc in topo["arcs"]:
        x = y = 0
        points = []
        for dx, dy in arc:
            x, y = x + dx, y + dy
            points.append([x * scale[0] + translate[0], y * scale[1] + translate[1]])
        arcs.append(points)

    def rings(indices: list[list[int]]) -> list[list[list[float]]]:
        out = []
        for ring in indices:
            points: list[list[float]] = []
            for i in ring:
                piece = arcs[i] if i >= 0 else arcs[~i][::-1]
                points.extend(piece if not points else piece[1:])
            if len(points) >= 4:
                out.append(points)
        return out

    collection = []
    for geometry in topo["objects"][name]["geometries"]:
        kind = geometry["type"]
        if kind == "Polygon":
            coordinates = rings(geometry["arcs"])
        elif kind == "MultiPolygon":
            coordinates = [kept for polygon in geometry["arcs"] if (kept := rings(polygon))]
        else:
            continue
        collection.append(
            {
                "type": "Feature",
                "id": geometry.get("id"),
                "properties": geometry.get("properties", {}),
                "geometry": {"type": kind, "coordinates": coordinates},
            }
        )
    return {"type": "FeatureCollection", "features": collection}


def borders(resolution: str) -> dict:
    """The land borders between countries (the arcs two countries share) as GeoJSON LineStrings."""
    topo = topology(resolution)
    uses: dict[int, int] = {}
    for geometry in topo["objects"]["countries"]["geometries"]:
        rings = geometry["arcs"] if geometry["type"] == "Polygon" else [r for p in geometry.get("arcs", []) for r in p]
        for r in rings:
            for i in r:
                uses[i if i >= 0 else ~i] = uses.get(i if i >= 0 else ~i, 0) + 1
    scale, translate = topo["transform"]["scale"], topo["transform"]["translate"]
    features = []
    for index, arc in enumerate(topo["arcs"]):
        if uses.get(index, 0) < 2 or len(arc) < 3:
            continue
        x = y = 0
        points = []
        for dx, dy in arc:
            x, y = x + dx, y + dy
            points.append([x * scale[0] + translate[0], y * scale[1] + translate[1]])
        features.append(
            {"type": "Feature", "properties": {"arc": index}, "geometry": {"type": "LineString", "coordinates": points}}
        )
    return {"type": "FeatureCollection", "features": features}


#: `make check` (CIRCLECUT_CHECK=1) takes every SAMPLE-th icon; `make test` takes them all.
SAMPLE = 10 if os.environ.get("CIRCLECUT_CHECK") == "1" else 1


def icons() -> list[Path]:
    """Every icon of bootstrap-icons (every ``SAMPLE``-th under `make check`)."""
    return sorted((package("bootstrap-icons") / "icons").glob("*.svg"))[::SAMPLE]


def glyph(character: str, per_curve: int = 8) -> list:
    """The contours of Roboto Regular's glyph for ``character``, in font units (2048 to the em), as
    closed polygons: its lines as they are, each quadratic Bézier at ``per_curve`` points. The
    on-curve points where a contour turns sharply stay corners of the polygon."""
    import numpy as np
    from fontTools.pens.basePen import BasePen
    from fontTools.ttLib import TTFont

    font = TTFont(package("roboto-fontface") / "fonts" / "roboto" / "Roboto-Regular.woff")
    glyphs = font.getGlyphSet()
    contours: list = []

    class Flattening(BasePen):
        def _moveTo(self, p):
            contours.append([p])

        def _lineTo(self, p):
            contours[-1].append(p)

        def _qCurveToOne(self, control, p):
            a, b, c = (np.array(q, dtype=float) for q in (contours[-1][-1], control, p))
            for t in np.linspace(0, 1, per_curve + 1)[1:]:
                contours[-1].append(tuple((1 - t) ** 2 * a + 2 * t * (1 - t) * b + t**2 * c))

        def _curveToOne(self, c1, c2, p):
            a, b, c, d = (np.array(q, dtype=float) for q in (contours[-1][-1], c1, c2, p))
            for t in np.linspace(0, 1, per_curve + 1)[1:]:
                contours[-1].append(
                    tuple((1 - t) ** 3 * a + 3 * t * (1 - t) ** 2 * b + 3 * t**2 * (1 - t) * c + t**3 * d)
                )

    glyphs[font.getBestCmap()[ord(character)]].draw(Flattening(glyphs))
    polygons = []
    for contour in contours:
        ring = np.array(contour, dtype=float)
        if len(ring) > 1 and np.array_equal(ring[0], ring[-1]):
            ring = ring[:-1]
        polygons.append(ring)
    return polygons


def outline(text: str):
    """svgelements' reading of an SVG drawing as a shapely MultiLineString: every visible polyline,
    polygon, rect and path (transforms applied), each curved segment at 200 points. Independent of
    circlecut's SVG reader; None for a drawing with nothing to draw."""
    import numpy as np
    import shapely
    import svgelements

    drawing = svgelements.SVG.parse(io.StringIO(text), reify=True)
    lines = []
    for element in drawing.elements():
        if not isinstance(element, svgelements.Shape) or isinstance(
            element, (svgelements.Circle, svgelements.Ellipse, svgelements.SimpleLine)
        ):
            continue
        if element.values.get("fill") == "none" and element.values.get("stroke", "none") in ("none", None):
            continue
        path = svgelements.Path(element)
        path.reify()
        for sub in path.as_subpaths():
            points: list[tuple[float, float]] = []
            for seg in sub:
                if isinstance(seg, svgelements.Close):
                    if points:
                        points.append(points[0])
                elif isinstance(seg, (svgelements.Move, svgelements.Line)):
                    points.append((seg.end.x, seg.end.y))
                else:
                    points.extend(map(tuple, np.asarray(seg.npoint(np.linspace(0, 1, 200)[1:]))))
            if len(points) >= 2:
                lines.append(shapely.LineString(points))
    return shapely.MultiLineString(lines) if lines else None


def hausdorff(a, b) -> float:
    """The Hausdorff distance between two dense line sets, vertex to line both ways."""
    import shapely

    if a is None or b is None:
        return 0.0
    to_b = shapely.distance(shapely.points(shapely.get_coordinates(a)), b).max()
    to_a = shapely.distance(shapely.points(shapely.get_coordinates(b)), a).max()
    return float(max(to_a, to_b))


def clear() -> None:
    """Removes the cache (the next test run fetches everything again)."""
    shutil.rmtree(CACHE, ignore_errors=True)
