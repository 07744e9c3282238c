"""circlecut on public data, as a GIS or design user would try it: Natural Earth's countries (npm
world-atlas), the US Census Bureau's counties and states (npm us-atlas) and the bootstrap-icons set,
fetched at test time and cached under out/data.

What is measured is what such a user checks: shared borders still shared (GEOS's coverage validator:
no polygon gains an invalid edge), valid polygons still valid, lines still simple and apart, files
small under a tolerance, and drawings that still look like themselves.
"""

import copy
import dataclasses
import functools
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import circlecut
import realdata
import support
from circlecut.formats import convert, read
from support import SCHEMES

shapely = pytest.importorskip("shapely")
EXE = Path(sys.executable).with_name("circlecut")
# Whole maps and icon sets: make check samples one case of each test.
pytestmark = pytest.mark.slow


def _geometries(document):
    return shapely.from_geojson([json.dumps(f["geometry"]) for f in document["features"] if f["geometry"]])


def _defects(geometries):
    """Per polygon: whether it has an edge the coverage validator finds invalid (a border that is not
    exactly its neighbour's, an overlap, a gap); and whether it is valid."""
    return ~shapely.is_empty(shapely.coverage_invalid_edges(geometries)), shapely.is_valid(geometries)


@pytest.fixture(scope="module")
def world110():
    document = realdata.countries("110m")
    return document, _defects(_geometries(document))


@pytest.fixture(scope="module")
def world50():
    document = realdata.countries("50m")
    return document, _defects(_geometries(document))


def _check(world, **settings):
    document, (defect_in, valid_in) = world
    out = circlecut.smooth(document, **settings)
    defect_out, valid_out = _defects(_geometries(out))
    new_defects = np.flatnonzero(defect_out & ~defect_in)
    new_invalid = np.flatnonzero(valid_in & ~valid_out)
    assert new_defects.size == 0, f"{new_defects.size} polygons' shared borders broke, e.g. feature {new_defects[0]}"
    assert new_invalid.size == 0, f"{new_invalid.size} valid polygons became invalid, e.g. feature {new_invalid[0]}"
    return out


@pytest.mark.parametrize("name", SCHEMES)
@pytest.mark.parametrize("levels", [1, 2, 3, 4, 5])
def test_countries_keep_their_shared_borders_and_stay_valid(world110, name, levels):
    if circlecut.scheme(name).arity == 3 and levels > 4:
        pytest.skip("a ternary scheme makes 243 times the points at 5 levels: 4 says as much")
    _check(world110, scheme=name, levels=levels)


#: Schemes whose levels do not settle on some country rings: those whose registry caveats say so (their
#: evidence is ``not_settling``, this test). On Alaska's ring at 110m, the distance from one level to the
#: next stays near 0.33° from level 3 on.
UNSETTLED = tuple(info["name"] for info in circlecut.schemes() if "not_settling" in info["evidence"])


@pytest.mark.parametrize("name", SCHEMES)
def test_countries_by_tolerance_keep_their_borders_and_stay_small(world110, name):
    if name in UNSETTLED:
        # The first arc that does not settle is named: either its decay is seen not to settle, or the
        # level the bound asks for is past the point budget first. A budget of 2 million points: the
        # default 50 million is reached too, after about 2 minutes of levels (lian3, measured).
        unsettled = (circlecut.NotSettlingError, circlecut.GoalOverBudgetError)
        with pytest.raises(unsettled, match=r"\(border \d+\): tolerance (0.05 )?is not reached"):
            circlecut.smooth(world110[0], name, tolerance=0.05, max_points=2_000_000)
        return
    out = _check(world110, scheme=name, tolerance=0.05)
    before = shapely.get_num_coordinates(_geometries(world110[0])).sum()
    after = shapely.get_num_coordinates(_geometries(out)).sum()
    assert after < 8 * before, (before, after)


@pytest.mark.parametrize("settings", [{"levels": 1}, {"levels": 3}, {"tolerance": 0.01}])
@pytest.mark.parametrize("name", ["lian4", "chaikin"])
def test_the_50m_countries_too(world50, name, settings):
    _check(world50, scheme=name, **settings)


def test_without_topology_borders_break_which_is_why_it_is_on(world110):
    document, (defect_in, _) = world110
    out = circlecut.smooth(document, "lian4", 3, topology=False)
    defect_out, _ = _defects(_geometries(out))
    assert (defect_out & ~defect_in).sum() > 100  # measured: 145 of the 177 countries


def test_a_topology_smoothed_arc_by_arc_keeps_every_border(world110):
    topology = realdata.topology("110m")
    from circlecut import formats

    document = formats.read(json.dumps(topology), "topojson")
    assert len(document.curves) == len(topology["arcs"])
    circlecut.smooth(document, "lian4", 3)
    as_geojson = json.loads(formats.convert(document, "geojson"))
    # The objects' features in order: the countries first (the land object follows).
    count = len(topology["objects"]["countries"]["geometries"])
    countries = {"type": "FeatureCollection", "features": as_geojson["features"][:count]}
    defect_in, valid_in = world110[1]
    defect_out, valid_out = _defects(_geometries(countries))
    assert len(defect_out) == len(defect_in)
    assert not (defect_out & ~defect_in).any() and not (valid_in & ~valid_out).any()
    again = json.loads(document.write())
    assert len(again["arcs"]) == len(topology["arcs"]) and "transform" not in again


@pytest.fixture(scope="module")
def us_counties():
    document = realdata.us("counties")
    return document, _defects(_geometries(document))


def _gaps(geometries):
    """The holes of the union of a map's polygons (each made valid first): gaps between neighbours."""
    union = shapely.union_all(shapely.make_valid(geometries))
    return [hole for part in shapely.get_parts(union) if part.geom_type == "Polygon" for hole in part.interiors]


@pytest.mark.parametrize("settings", [{"levels": 3}, {"tolerance": 0.05}, {"tolerance": 0.05, "keep_corners": 100}])
def test_us_counties_keep_their_borders_beside_counties_invalid_in_the_input(us_counties, settings):
    """3,231 counties on the GeoJSON route, 22 of them invalid as given (rings that run back along
    themselves): no gap opens between neighbours, no valid county becomes invalid, and only the
    invalid ones and the counties touching them gain a coverage defect (an overlap the input already
    had, now noded; measured: 9 of them at 3 levels)."""
    document, (defect_in, valid_in) = us_counties
    before = _geometries(document)
    out = circlecut.smooth(document, "lian4", **settings)
    after = _geometries(out)
    assert len(after) == len(before) == 3231
    defect_out, valid_out = _defects(after)
    new_invalid = np.flatnonzero(valid_in & ~valid_out)
    assert new_invalid.size == 0, f"{new_invalid.size} valid counties became invalid, e.g. {new_invalid[0]}"
    _, touching = shapely.STRtree(before).query(before[~valid_in], predicate="intersects")
    near_invalid = np.zeros(len(before), bool)
    near_invalid[touching] = True
    new_defects = np.flatnonzero(defect_out & ~defect_in & ~near_invalid)
    assert new_defects.size == 0, f"{new_defects.size} counties' borders broke, e.g. {new_defects[0]}"
    assert len(_gaps(before)) <= 1 and len(_gaps(after)) <= len(_gaps(before))


def test_us_counties_by_tolerance_are_kept_valid_by_the_guard_not_by_luck(us_counties):
    document, (_, valid_in) = us_counties
    kept = _geometries(circlecut.smooth(document, "lian4", tolerance=0.05, on_invalid="keep"))
    assert (valid_in & ~shapely.is_valid(kept)).sum() >= 3  # measured: 7, crossing themselves or too short
    with pytest.raises(circlecut.InputError, match=r"feature \d+: .*: smoothed, it crosses"):
        circlecut.smooth(document, "lian4", tolerance=0.05, on_invalid="raise")


@pytest.mark.parametrize("settings", [{"levels": 3}, {"tolerance": 0.05}])
def test_us_states_keep_every_border(settings):
    document = realdata.us("states")
    _check((document, _defects(_geometries(document))), scheme="lian4", **settings)


def test_us_counties_as_topojson_keep_every_border():
    """The TopoJSON route: the counties before and after, both as circlecut writes them in GeoJSON
    (rings that quantisation collapsed padded to 4 positions, as topojson-client does)."""
    from circlecut import formats

    def counties(document):
        collection = json.loads(formats.convert(document, "geojson"))
        return _geometries({"features": collection["features"][:3231]})

    topology = json.dumps(realdata.us_topology("counties"))
    before = counties(formats.read(topology, "topojson"))
    document = formats.read(topology, "topojson")
    circlecut.smooth(document, "lian4", tolerance=0.05)
    (defect_in, valid_in), (defect_out, valid_out) = _defects(before), _defects(counties(document))
    assert len(before) == 3231 and valid_in.sum() > 3100
    assert not (valid_in & ~valid_out).any() and not (defect_out & ~defect_in).any()


@pytest.mark.postgres
def test_us_counties_as_wkt_arcs_stay_valid_and_write_shared_arcs_alike(tmp_path):
    """The counties' TopoJSON (3,231 counties, 56 states, the nation) written as WKT arcs within
    0.05°, read back by PostGIS: one geometry per feature, its holes in it; every polygon valid as
    given stays valid (linearised within 1e-4 by PostGIS); and an arc that two neighbours write, by
    the same ends, has the same midpoint, digit for digit."""
    import postgis

    source = realdata.package("us-atlas") / "counties-10m.json"
    written = {}
    for name, args in (("input", ["--levels", "0"]), ("arcs", ["--arcs", "--tolerance", "0.05"])):
        written[name] = tmp_path / f"{name}.wkt"
        done = subprocess.run(
            [str(EXE), "smooth", str(source), "-o", str(written[name]), "-q", *args], capture_output=True, text=True
        )
        assert done.returncode == 0, done.stderr
    lines = {name: path.read_text().splitlines() for name, path in written.items()}
    assert len(lines["input"]) == len(lines["arcs"]) == 3231 + 56 + 1
    midpoints: dict[frozenset, set] = {}
    writers: dict[frozenset, int] = {}
    for line in lines["arcs"]:
        for ends, mid in support.wkt_arcs(line):
            midpoints.setdefault(ends, set()).add(mid)
            writers[ends] = writers.get(ends, 0) + 1
    shared = [ends for ends, count in writers.items() if count >= 2]
    assert len(shared) > 10000, f"neighbours write their borders' arcs by the same ends ({len(shared)})"

    def near_twins(mids):
        """Midpoints of one pair of ends that name the same arc (a circle's two halves differ)."""
        points = np.array([[float(v) for v in m.split()] for m in mids])
        return sum(np.hypot(*(p - q)) < 1e-6 for i, p in enumerate(points) for q in points[i + 1 :])

    differing = [ends for ends in shared if near_twins(midpoints[ends])]
    assert not differing, f"{len(differing)} arcs written with two midpoints, e.g. {sorted(differing[0])}"
    with postgis.server() as sql:
        for name, rows in lines.items():
            sql(f"CREATE TABLE {name} (id int, g geometry);")
            sql(f"INSERT INTO {name} VALUES " + ",".join(f"({i}, ST_GeomFromText('{w}'))" for i, w in enumerate(rows)))
        arcs, holes = sql(
            "SELECT count(*) FILTER (WHERE ST_HasArc(g)), "
            "max(ST_NumInteriorRings(ST_GeometryN(ST_CurveToLine(g), 1))) FROM arcs;"
        ).split("|")
        assert int(arcs) > 2500 and int(holes) >= 1  # measured: 2,985 of 3,288 with arcs
        broken = sql(
            "SELECT count(*) FROM input JOIN arcs a USING (id) "
            "WHERE ST_IsValid(input.g) AND NOT ST_IsValid(ST_CurveToLine(a.g, 1e-4, 1, 1));"
        )
        assert broken == "0", f"{broken} valid polygons became invalid"


def test_borders_as_lines_stay_simple_and_meet_only_where_they_met():
    lines = realdata.borders("110m")
    before = _geometries(lines)
    out = _geometries(circlecut.smooth(lines, "lian4", 4))
    assert shapely.is_simple(out).all()
    tree = shapely.STRtree(out)
    for i, j in tree.query(out, predicate="intersects").T:
        if i < j:
            meet = shapely.intersection(out[i], out[j])
            # Only at their nodes, or where the input lines already met.
            allowed = shapely.union_all(
                [shapely.boundary(before[i]), shapely.boundary(before[j]), shapely.intersection(before[i], before[j])]
            )
            assert shapely.within(meet, allowed), (i, j, meet)


def test_tolerance_gives_few_points_within_it_of_the_limit_on_real_arcs():
    """tolerance=T: within T of a level 3 finer than the one reached, with at most twice the points
    shapely's simplify(T) keeps of that finer level; on 100 land borders of the world."""
    from circlecut.accuracy import choose_level

    lines = realdata.borders("110m")["features"]
    rng = np.random.default_rng(7)
    chosen = circlecut.scheme("lian4")
    ratios = []
    for feature in rng.choice(lines, size=100, replace=False):
        arc = np.array(feature["geometry"]["coordinates"])
        size = float(np.ptp(arc, axis=0).max())
        tolerance = 1e-3 * size
        curve = circlecut.subdivide(arc, "lian4", closed=False, tolerance=tolerance)
        level, _ = choose_level(chosen, arc, False, circlecut.Options(tolerance=tolerance))
        finer = circlecut.subdivide(arc, "lian4", level + 3, closed=False)
        assert realdata.hausdorff(shapely.LineString(curve), shapely.LineString(finer)) <= tolerance
        simplified = len(shapely.get_coordinates(shapely.simplify(shapely.LineString(finer), tolerance)))
        ratios.append(len(curve) / simplified)
    assert max(ratios) <= 2, max(ratios)


@pytest.fixture(scope="module")
def icons():
    """Every icon's name and text."""
    return [(path.name, path.read_text()) for path in realdata.icons()]


@functools.cache
def _icon_as_read(text):
    """circlecut's reading of an icon and its curves as lines, read once per test process (the tests
    below smooth copies of its curves)."""
    from circlecut import formats

    document = formats.read(text, "svg")
    return document, shapely.MultiLineString([_ring(c) for c in document.curves]) if document.curves else None


def test_icons_are_read_and_written_within_the_flattening_tolerance(icons):
    """circlecut's reading of each icon, written back as paths and read by svgelements, lies within the
    flattening tolerance (1/1000 of the 16 × 16 viewBox's diagonal) of svgelements' reading of it."""
    worst = max(
        (realdata.hausdorff(realdata.outline(_icon_as_read(text)[0].write()), realdata.outline(text)), name)
        for name, text in icons
    )
    assert len(icons) > 2000 // realdata.SAMPLE
    assert worst[0] <= 1.02e-3 * 16 * np.sqrt(2), worst


def _smoothing_errors(icons, **settings):
    """Per icon: how far the smoothed curves lie from the curves as read (both in drawing units), as a
    fraction of the icon's 16 units. With the test above, the distance to the original outline is at
    most this plus the flattening tolerance, 1.4e-3 of 16."""
    errors = []
    for name, text in icons:
        read, before = _icon_as_read(text)
        if before is None:
            continue
        document = copy.copy(read)
        document.curves = [dataclasses.replace(c) for c in read.curves]
        circlecut.smooth(document, **settings)
        after = shapely.MultiLineString([_ring(c) for c in document.curves])
        errors.append((realdata.hausdorff(after, before) / 16, name))
    return errors


def _ring(curve):
    points = np.asarray(curve.points)
    return np.vstack([points, points[:1]]) if curve.closed else points


@pytest.mark.parametrize("name", ["chaikin", "lian4"])
def test_icons_keep_their_outline_where_their_corners_are_kept(icons, name):
    """With corners of 60° and more kept, 9 icons in 10 stay within 2% of their size of the original
    outline (measured: chaikin 90.0%, lian4 89.4% of 2,077); the others have corners of 25°–60°
    between long straight edges, which the schemes round. With corners of 30° kept, every icon stays
    within 4%."""
    errors = np.array([e for e, _ in _smoothing_errors(icons, scheme=name, levels=3, keep_corners=60)]) + 1.42e-3
    assert np.mean(errors <= 0.02) >= 0.88 and errors.max() <= 0.08
    tight = np.array([e for e, _ in _smoothing_errors(icons, scheme=name, levels=3, keep_corners=30)]) + 1.42e-3
    assert tight.max() <= 0.04


def _pieces(spline):
    """Each piece of a spline by its two ends, whichever way it is run."""
    return {tuple(sorted([tuple(p[0:2]), tuple(p[2:4])])) for p in spline.pieces.tolist()}


@pytest.mark.parametrize("name", ["lian4", "chaikin"])
@pytest.mark.parametrize("tolerance", [1e-2, 1e-3])
def test_arcs_of_a_map_keep_every_shared_border_and_stay_valid(world110, name, tolerance):
    document, (defect_in, valid_in) = world110
    chosen = circlecut.scheme(name)

    def fitted(topology):
        doc = read(json.dumps(document), "geojson")
        splines = circlecut.arcs.limit_collection(
            chosen,
            [c.array() for c in doc.curves],
            [c.closed for c in doc.curves],
            circlecut.Options(tolerance=tolerance, topology=topology),
        )
        for curve, spline in zip(doc.curves, splines):
            curve.points = spline.sample() if len(spline) else curve.array()
        return splines, _defects(_geometries(json.loads(convert(doc, "geojson"))))

    splines, (defect_out, valid_out) = fitted(True)
    assert not (defect_out & ~defect_in).any(), f"borders broke at features {np.flatnonzero(defect_out & ~defect_in)}"
    assert not (valid_in & ~valid_out).any(), f"polygons became invalid: {np.flatnonzero(valid_in & ~valid_out)}"
    for spline in splines:
        if len(spline):
            smooth = np.delete(np.arange(len(spline)), [(c - 1) % len(spline) for c in spline.corners])
            assert (spline.tangent_jumps()[smooth] <= support.joint_allowance(spline)[smooth]).all()
    pieces = [_pieces(s) for s in splines]
    shared = sum(len(a & b) for i, a in enumerate(pieces) for b in pieces[i + 1 :])
    assert shared > 500, "neighbours share the arcs of their border"
    _, (defect_alone, _) = fitted(False)
    assert (defect_alone & ~defect_in).sum() > 100, "fitted one by one, neighbours' arcs differ"


@pytest.mark.parametrize("topology", [True, False])
def test_a_map_by_tolerance_crosses_into_the_core_a_few_times_whatever_its_curves(world50, monkeypatch, topology):
    """The core plans every curve's level, and keeps the map valid: the 50m countries (1,600 rings,
    3,000 borders) by tolerance take one native call per collection smoothed (the borders, and the
    rings that share none), not one per curve."""
    from circlecut import pipeline

    calls = []
    smooth, crossings = pipeline._native.smooth_collection, pipeline._native.crossings

    def counting_smooth(scheme, collection, *args):
        calls.append(("smooth_collection", collection.curves))
        return smooth(scheme, collection, *args)

    def counting_crossings(*args):
        calls.append(("crossings", len(args[1]) - 1))
        return crossings(*args)

    monkeypatch.setattr(pipeline._native, "smooth_collection", counting_smooth)
    monkeypatch.setattr(pipeline._native, "crossings", counting_crossings)
    circlecut.smooth(world50[0], "lian4", tolerance=1e-3, topology=topology)
    assert 1 <= len(calls) <= 2 and all(kind == "smooth_collection" for kind, _ in calls), calls
    assert sum(curves for _, curves in calls) > 1000, calls
