"""The QGIS plugin (hosts/qgis, zipped by `make qgis-plugin`), installed from its zip into a throwaway
QGIS profile and run headless by Debian's `qgis_process` on GeoPackages: attributes, CRS and row
order are kept; the geometries are the library's (the same call on the same features); shared borders
stay shared; the arcs algorithm writes curved geometry."""

import json
import os
import re
import sqlite3
import struct
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

import circlecut

pytestmark = [
    pytest.mark.gis,
    pytest.mark.skipif(not os.path.exists("/usr/bin/qgis_process"), reason="Debian's qgis is not installed"),
]
geopandas = pytest.importorskip("geopandas")
shapely = pytest.importorskip("shapely")

ROOT = Path(__file__).parents[1]
# Debian's /usr/bin/qgis_process is a wrapper that passes --noversioncheck (from /etc/default/qgis),
# which qgis_process itself refuses ("Command --noversioncheck not known!"): the program is run directly.
QGIS_PROCESS = "/usr/bin/qgis_process.bin" if os.path.exists("/usr/bin/qgis_process.bin") else "qgis_process"


@pytest.fixture(scope="module")
def qgis(tmp_path_factory):
    """``qgis_process`` with the plugin installed from its zip into a profile of its own."""
    home = tmp_path_factory.mktemp("qgis-home")
    zipped = home / "circlecut-qgis.zip"
    subprocess.run([sys.executable, str(ROOT / "tools" / "qgis_plugin.py"), str(zipped)], check=True, timeout=120)
    profile = home / ".local" / "share" / "QGIS" / "QGIS3" / "profiles" / "default"
    with zipfile.ZipFile(zipped) as archive:
        archive.extractall(profile / "python" / "plugins")
    (profile / "QGIS").mkdir(parents=True)
    (profile / "QGIS" / "QGIS3.ini").write_text("[PythonPlugins]\ncirclecut_qgis=true\n")
    env = {**os.environ, "HOME": str(home), "QT_QPA_PLATFORM": "offscreen", "PYTHONPATH": ""}

    def run(*arguments):
        done = subprocess.run([QGIS_PROCESS, *arguments], capture_output=True, text=True, env=env, timeout=600)
        return done

    return run


def countries(tmp_path):
    import realdata

    frame = geopandas.GeoDataFrame.from_features(realdata.countries("110m")["features"], crs="EPSG:4326")
    frame["rank"] = np.arange(len(frame))
    path = tmp_path / "countries.gpkg"
    frame.to_file(path, driver="GPKG", layer="countries")
    return frame, path


def test_the_provider_lists_its_algorithms(qgis):
    listed = qgis("list")
    assert "circlecut:smooth" in listed.stdout and "circlecut:arcs" in listed.stdout, listed.stdout + listed.stderr


def test_smooth_keeps_attributes_crs_order_and_shared_borders_and_equals_the_library(qgis, tmp_path):
    frame, source = countries(tmp_path)
    target = tmp_path / "smoothed.gpkg"
    scheme = [s["name"] for s in circlecut.schemes()].index("lian4")
    done = qgis("run", "circlecut:smooth", "--", f"INPUT={source}", f"SCHEME={scheme}", "LEVELS=2", f"OUTPUT={target}")
    assert done.returncode == 0, done.stdout + done.stderr
    out = geopandas.read_file(target)
    assert out.crs == frame.crs and list(out["rank"]) == list(frame["rank"])
    assert list(out["name"]) == list(frame["name"])
    # The library on the same features, as the plugin hands them over (GeoJSON of QGIS's geometries).
    expected = circlecut.smooth(json.loads(frame.to_json()), "lian4", 2)
    for got, want in zip(out.geometry, expected["features"]):
        want = shapely.geometry.shape(want["geometry"])
        if want.geom_type == "Polygon" and got.geom_type == "MultiPolygon":  # the layer's type is multi
            want = shapely.MultiPolygon([want])
        assert shapely.equals_exact(shapely.normalize(got), shapely.normalize(want), 0), got.wkt[:80]  # bit for bit
    valid_before = frame.geometry.is_valid
    assert (out.geometry.is_valid | ~valid_before).all()  # no polygon made invalid
    valid = set(np.flatnonzero(valid_before))  # GEOS cannot intersect the five invalid in the data

    def share(g, i, j):
        return g[i].intersection(g[j]).length > 0

    pairs = [(i, j) for i, j in zip(*np.triu_indices(len(frame), 1)) if i in valid and j in valid]
    neighbours = [(i, j) for i, j in pairs if share(frame.geometry, i, j)]
    kept = sum(share(out.geometry, i, j) for i, j in neighbours)
    assert len(neighbours) > 200 and kept == len(neighbours)


def test_scheme_parameters_come_from_the_registry(qgis, tmp_path):
    frame, source = countries(tmp_path)
    target = tmp_path / "kappa.gpkg"
    scheme = [s["name"] for s in circlecut.schemes()].index("lian4")
    done = qgis(
        "run", "circlecut:smooth", "--", f"INPUT={source}", f"SCHEME={scheme}", "LEVELS=2", "PARAM_KAPPA=0.5",
        "PARAM_W=0.1", "TOPOLOGY=false", f"OUTPUT={target}",
    )  # fmt: skip
    assert done.returncode == 0, done.stdout + done.stderr
    help_text = qgis("help", "circlecut:smooth").stdout
    for info in circlecut.schemes():
        for param in info["params"]:
            assert f"PARAM_{param['name'].upper()}" in help_text
    expected = circlecut.smooth(json.loads(frame.to_json()), "lian4", 2, kappa=0.5, topology=False)  # w: not lian4's
    for got, want in zip(geopandas.read_file(target).geometry, expected["features"]):
        want = shapely.geometry.shape(want["geometry"])
        if want.geom_type == "Polygon":
            want = shapely.MultiPolygon([want])
        assert shapely.equals_exact(shapely.normalize(got), shapely.normalize(want), 0)


def test_arcs_write_curved_geometry(qgis, tmp_path):
    _, source = countries(tmp_path)
    target = tmp_path / "arcs.gpkg"
    done = qgis("run", "circlecut:arcs", "--", f"INPUT={source}", "TOLERANCE=0.01", f"OUTPUT={target}")
    assert done.returncode == 0, done.stdout + done.stderr
    with sqlite3.connect(target) as db:
        table = db.execute("SELECT table_name FROM gpkg_contents").fetchone()[0]
        blobs = [row[0] for row in db.execute(f'SELECT geom FROM "{table}"')]
    kinds = set()
    for blob in blobs:
        flags = blob[3]
        envelope = {0: 0, 1: 32, 2: 48, 3: 48, 4: 64}[(flags >> 1) & 7]
        wkb = blob[8 + envelope :]
        kinds.add(int.from_bytes(wkb[1:5], "little" if wkb[0] == 1 else "big") % 1000)
    assert kinds <= {10, 12} and 12 in kinds  # CurvePolygon, MultiSurface
    # Point by point what the library writes of the same features (`circlecut smooth --arcs` to WKT):
    # shared borders fitted once and held valid, each ring's arcs by their start, middle and end.
    from circlecut import formats

    frame = geopandas.read_file(source)
    features = [{"type": "Feature", "properties": {}, "geometry": shapely.geometry.mapping(g)} for g in frame.geometry]
    document = formats.read(json.dumps({"type": "FeatureCollection", "features": features}), "geojson")
    circlecut.arcs.limit_document(circlecut.scheme("lian4"), document, circlecut.Options(tolerance=0.01))
    expected = formats.convert(document, "wkt").splitlines()
    assert len(expected) == len(blobs) == len(frame)
    for blob, text in zip(blobs, expected):
        envelope = {0: 0, 1: 32, 2: 48, 3: 48, 4: 64}[(blob[3] >> 1) & 7]
        want = [
            [float(v) for v in pair.split()] for pair in re.findall(r"-?[\d.]+(?:e-?\d+)? -?[\d.]+(?:e-?\d+)?", text)
        ]
        assert _wkb_points(blob[8 + envelope :]) == want


def _wkb_points(wkb):
    """Every position of a (curved) WKB geometry, in order: a reader of its own, so that what QGIS
    wrote is compared with the library's numbers exactly."""
    out = []

    def walk(at):
        order = "<" if wkb[at] == 1 else ">"
        kind = struct.unpack_from(order + "I", wkb, at + 1)[0] % 1000
        at += 5
        if kind in (2, 8):  # LineString, CircularString
            (count,) = struct.unpack_from(order + "I", wkb, at)
            out.extend(list(p) for p in struct.iter_unpack(order + "dd", wkb[at + 4 : at + 4 + 16 * count]))
            return at + 4 + 16 * count
        (count,) = struct.unpack_from(order + "I", wkb, at)
        at += 4
        if kind == 3:  # Polygon: bare rings
            for _ in range(count):
                (points,) = struct.unpack_from(order + "I", wkb, at)
                out.extend(list(p) for p in struct.iter_unpack(order + "dd", wkb[at + 4 : at + 4 + 16 * points]))
                at += 4 + 16 * points
            return at
        for _ in range(count):  # CompoundCurve, CurvePolygon, Multi*: geometries
            at = walk(at)
        return at

    walk(0)
    return out


def test_bad_settings_fail_with_the_library_s_message(qgis, tmp_path):
    _, source = countries(tmp_path)
    done = qgis("run", "circlecut:arcs", "--", f"INPUT={source}", "TOLERANCE=0", f"OUTPUT={tmp_path / 'x.gpkg'}")
    assert done.returncode != 0 and "need a tolerance" in done.stdout + done.stderr


RENDER = """
import os
import sys
from qgis.core import QgsApplication, QgsVectorLayer, QgsMapSettings, QgsMapRendererSequentialJob, QgsRectangle
from qgis.core import QgsFillSymbol
from qgis.PyQt.QtCore import QSize
from qgis.PyQt.QtGui import QColor

app = QgsApplication([], False)
app.initQgis()
before = QgsVectorLayer(sys.argv[1], "before", "ogr")
after = QgsVectorLayer(sys.argv[2], "after", "ogr")
grey = {"color": "0,0,0,0", "outline_color": "150,150,150", "outline_style": "dash"}
red = {"color": "255,235,205,180", "outline_color": "198,40,40", "outline_width": "0.5"}
before.renderer().setSymbol(QgsFillSymbol.createSimple(grey))
after.renderer().setSymbol(QgsFillSymbol.createSimple(red))
settings = QgsMapSettings()
settings.setLayers([before, after])
settings.setBackgroundColor(QColor(255, 255, 255))
settings.setOutputSize(QSize(900, 600))
settings.setExtent(QgsRectangle(-12, 35, 30, 60))
job = QgsMapRendererSequentialJob(settings)
job.start()
job.waitForFinished()
ok = job.renderedImage().save(sys.argv[3], "png")
os._exit(0 if ok else 1)  # QGIS 3.22's exitQgis() can crash on the way out, after the work is done
"""


def test_qgis_draws_the_smoothed_map(qgis, tmp_path):
    """QGIS's own renderer draws Europe before (grey) and after (red) circlecut:smooth
    (out/qgis-map.png; docs/qgis.png after review)."""
    _, source = countries(tmp_path)
    target = tmp_path / "smoothed.gpkg"
    done = qgis("run", "circlecut:smooth", "--", f"INPUT={source}", "SCHEME=4", "LEVELS=3", f"OUTPUT={target}")
    assert done.returncode == 0, done.stdout + done.stderr
    picture = ROOT / "out" / "qgis-map.png"
    picture.parent.mkdir(exist_ok=True)
    picture.unlink(missing_ok=True)
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen", "HOME": str(tmp_path), "PYTHONPATH": ""}
    drawn = subprocess.run(
        ["/usr/bin/python3", "-c", RENDER, str(source), str(target), str(picture)],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )
    assert drawn.returncode == 0 and picture.stat().st_size > 20_000, drawn.stderr
