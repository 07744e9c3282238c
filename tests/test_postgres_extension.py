"""The PostgreSQL extension (`make postgres`), in a throwaway PostGIS server: CREATE EXTENSION
circlecut; every scheme equals the Python API bit for bit, the SRID is kept, NULL and empty pass
through, bad input is a PostgreSQL error in the core's words (the server lives on), and a parallel
plan gives the same rows as a serial one."""

import os

import numpy as np
import pytest

import circlecut

pytestmark = pytest.mark.postgres

shapely = pytest.importorskip("shapely")
postgis = pytest.importorskip("postgis")

CONTROL = "/usr/share/postgresql/15/extension/circlecut.control"
POLYGON = "POLYGON((0 0, 10 0, 10 6, 0 6, 0 0), (2 2, 4 2, 3 4, 2 2))"
LINE = "LINESTRING(0 0, 3 1, 5 4, 9 4)"


@pytest.fixture(scope="module")
def sql():
    if not os.path.exists(CONTROL):
        pytest.skip("the extension is not installed: make postgres builds and installs it")
    with postgis.server() as run:
        run("CREATE EXTENSION circlecut;")
        yield run


def geometry(sql, expression):
    """The geometry an SQL expression gives, read from its WKB by shapely (an independent reader)."""
    return shapely.from_wkb(bytes.fromhex(sql(f"SELECT encode(ST_AsBinary({expression}), 'hex');")))


def rings_of(polygon):
    return [np.asarray(polygon.exterior.coords)] + [np.asarray(r.coords) for r in polygon.interiors]


def expected_ring(ring, *args, **settings):
    smoothed = circlecut.subdivide(ring[:-1], *args, closed=True, **settings)
    return np.vstack([smoothed, smoothed[:1]])


def test_the_schemes_are_the_registry_s(sql):
    rows = sql("SELECT name, preserves FROM circlecut_schemes();").splitlines()
    assert [r.split("|") for r in rows] == [[e["name"], e["preserves"]] for e in circlecut.registry()]
    kappa = sql("SELECT params->'kappa'->>'default' FROM circlecut_schemes() WHERE name = 'lian4';")
    lian4 = next(e for e in circlecut.registry() if e["name"] == "lian4")
    assert float(kappa) == next(p["default"] for p in lian4["params"] if p["name"] == "kappa")


@pytest.mark.parametrize("name", [e["name"] for e in circlecut.registry()])
def test_every_scheme_equals_the_python_api_bit_for_bit(sql, name):
    got = geometry(sql, f"circlecut_smooth(ST_GeomFromText('{POLYGON}'), '{name}', 3)")
    for ring, smoothed in zip(rings_of(shapely.from_wkt(POLYGON)), rings_of(got)):
        np.testing.assert_array_equal(smoothed, expected_ring(ring, name, 3))
    line = geometry(sql, f"circlecut_smooth(ST_GeomFromText('{LINE}'), '{name}', 2)")
    points = np.asarray(shapely.from_wkt(LINE).coords)
    np.testing.assert_array_equal(np.asarray(line.coords), circlecut.subdivide(points, name, 2, closed=False))


def test_tolerance_parameters_and_kept_corners_equal_the_python_api(sql):
    ring = np.asarray(shapely.from_wkt(POLYGON).exterior.coords)
    cases = [
        ("'lian4', tolerance => 1e-4", {"tolerance": 1e-4}),
        ("'lian4', 4, params => '{\"kappa\": 0.5}'", {"levels": 4, "kappa": 0.5}),
        ("'chaikin', 3, keep_corners => 60", {"levels": 3, "keep_corners": 60}),
        ("'dlg4', 3, keep_corners => 100", {"levels": 3, "keep_corners": 100}),
    ]
    for arguments, settings_ in cases:
        got = geometry(sql, f"circlecut_smooth(ST_GeomFromText('{POLYGON}'), {arguments})")
        scheme = arguments.split(",")[0].strip("'")
        np.testing.assert_array_equal(np.asarray(got.exterior.coords), expected_ring(ring, scheme, **settings_))


def test_the_srid_multi_geometries_null_and_empty_pass_through(sql):
    multi = "MULTIPOLYGON(((0 0, 4 0, 0 3, 0 0)), ((10 10, 14 10, 10 13, 10 10)))"
    assert sql(f"SELECT ST_SRID(circlecut_smooth(ST_GeomFromText('{multi}', 4326)));") == "4326"
    assert sql(f"SELECT ST_GeometryType(circlecut_smooth(ST_GeomFromText('{multi}', 4326)));") == "ST_MultiPolygon"
    got = geometry(sql, f"circlecut_smooth(ST_GeomFromText('{multi}'), 'lian4', 8)")
    for part, centre in zip(got.geoms, [(1, 1), (11, 11)]):  # each triangle's curve is its incircle
        assert abs(part.area - np.pi) < 1e-3 and part.centroid.distance(shapely.Point(centre)) < 1e-3
    assert sql("SELECT circlecut_smooth(NULL::geometry) IS NULL;") == "t"
    for empty in ["LINESTRING EMPTY", "POLYGON EMPTY", "GEOMETRYCOLLECTION EMPTY", "POINT(1 2)"]:
        same = f"SELECT ST_Equals(circlecut_smooth(ST_GeomFromText('{empty}')), ST_GeomFromText('{empty}'))"
        assert sql(f"{same} OR ST_IsEmpty(circlecut_smooth(ST_GeomFromText('{empty}')));") == "t", empty


@pytest.mark.parametrize(
    "call,message",
    [
        (f"circlecut_smooth(ST_GeomFromText('{LINE}'), 'nope')", "unknown scheme"),
        (f"circlecut_smooth(ST_GeomFromText('{LINE}'), 'lian4', -1)", "levels must be 0 or more, got -1"),
        (f"circlecut_smooth(ST_GeomFromText('{LINE}'), 'lian4', 2, 1e-3)", "not both"),
        (f"circlecut_smooth(ST_GeomFromText('{LINE}'), 'lian4', 99)", "levels"),
        (f"circlecut_smooth(ST_GeomFromText('{LINE}'), 'lian4', tolerance => -1)", "tolerance"),
        (f"circlecut_smooth(ST_GeomFromText('{LINE}'), 'lian4', keep_corners => 200)", "keep_corners"),
        (f"circlecut_smooth(ST_GeomFromText('{LINE}'), params => '{{\"kappa\": -1}}')", "kappa"),
        (f"circlecut_smooth(ST_GeomFromText('{LINE}'), params => '[1]')", "params must be a JSON object"),
        (f"circlecut_smooth(ST_GeomFromText('{LINE}'), params => '{{\"w\": 0.1}}')", "no parameter"),
        ("circlecut_smooth(ST_GeomFromText('LINESTRING Z(0 0 1, 1 1 1, 2 0 1)'))", "z or m coordinates"),
        (
            "circlecut_smooth(ST_Collect(ST_MakePoint(5, 5), ST_MakePolygon(ST_MakeLine(ARRAY[ST_MakePoint(0, 0), "
            "ST_MakePoint('NaN', 1), ST_MakePoint(1, 0), ST_MakePoint(0, 0)]))))",
            "part 1: ring 0: point 1 has a non-finite coordinate",
        ),
        ("circlecut_smooth(ST_MakeLine(ST_MakePoint(0, 0), ST_MakePoint('Infinity', 1)))", "line: point 1"),
        ("circlecut_smooth(ST_GeomFromText('CIRCULARSTRING(0 0, 1 1, 2 0)'))", "curved geometry"),
        (f"circlecut_smooth(ST_GeomFromText('{LINE}'), 'chaikin', 30)", "points"),
    ],
)
def test_bad_input_is_an_error_in_the_core_s_words_and_the_server_lives_on(sql, call, message):
    with pytest.raises(RuntimeError) as error:
        sql(f"\\set VERBOSITY verbose\nSELECT {call};")
    text = str(error.value)
    assert "22023" in text and message in text, text
    assert sql("SELECT 1;") == "1"


def test_a_parallel_plan_gives_the_rows_of_a_serial_one(sql):
    sql(
        "DROP TABLE IF EXISTS shapes; CREATE TABLE shapes AS SELECT id, ST_Buffer(ST_MakePoint(id % 100, id / 100), "
        "0.4, 2) AS geom FROM generate_series(0, 19999) AS id; ANALYZE shapes;"
    )
    smoothed = "encode(ST_AsEWKB(circlecut_smooth(geom, 'lian4', 2)), 'hex')"
    digest = f"SELECT md5(string_agg({smoothed}, '' ORDER BY id)) FROM shapes"
    serial = sql(f"SET max_parallel_workers_per_gather = 0; {digest};")
    forced = (
        "SET parallel_setup_cost = 0; SET parallel_tuple_cost = 0; SET min_parallel_table_scan_size = 0; "
        "SET max_parallel_workers_per_gather = 2; "
    )
    plan = sql(f"{forced} EXPLAIN {digest};")
    assert "Gather" in plan, plan
    assert sql(f"{forced} {digest};") == serial


GRID = """
CREATE OR REPLACE FUNCTION lattice(i int, j int) RETURNS geometry LANGUAGE sql IMMUTABLE AS
    $$ SELECT ST_MakePoint(i + 0.2 * sin(3 * j + i), j + 0.2 * cos(2 * i + j)) $$;
DROP TABLE IF EXISTS grid;
CREATE TABLE grid AS SELECT i * 10 + j AS id, ST_MakePolygon(ST_MakeLine(ARRAY[
    lattice(i, j), lattice(i + 1, j), lattice(i + 1, j + 1), lattice(i, j + 1), lattice(i, j)])) AS geom
FROM generate_series(0, 9) AS i, generate_series(0, 9) AS j;
"""


def test_a_coverage_keeps_its_shared_borders_bit_for_bit(sql):
    sql(GRID)  # 100 jittered quadrilaterals, every inner edge shared by two of them
    measure = (
        "SELECT count(*), sum(ST_Area(g)) - ST_Area(ST_Union(g)), ST_NumGeometries(ST_Union(g)), "
        "ST_NumInteriorRings(ST_GeometryN(ST_Union(g), 1)), bool_and(ST_IsValid(g)) FROM ({}) AS s;"
    )
    together = "SELECT circlecut_smooth_coverage(geom, 'lian4', 3) OVER () AS g FROM grid"
    count, overlap, parts, holes, valid = sql(measure.format(together)).split("|")
    assert (count, parts, holes, valid) == ("100", "1", "0", "t") and abs(float(overlap)) < 1e-9
    # Alone, each quadrilateral shrinks away from its neighbours: the union falls apart.
    alone = sql(measure.format("SELECT circlecut_smooth(geom, 'lian4', 3) AS g FROM grid")).split("|")
    assert int(alone[2]) > 50
    # Neighbours share the smoothed border's points exactly: the same float64s on both sides.
    rows = sql(
        "SELECT id, encode(ST_AsBinary(g), 'hex') FROM (SELECT id, circlecut_smooth_coverage(geom, 'lian4', 3) "
        "OVER () AS g FROM grid) AS s ORDER BY id;"
    ).splitlines()
    points = {
        int(i): {tuple(p) for p in np.asarray(shapely.from_wkb(bytes.fromhex(h)).exterior.coords)}
        for i, h in (r.split("|") for r in rows)
    }
    for i in range(100):
        for j in (i + 1, i + 10):  # the neighbour above and the one to the right
            if j < 100 and (j != i + 1 or i % 10 != 9):
                assert len(points[i] & points[j]) >= 2**3 + 1, (i, j)


#: A hole whose sharp corner dlg4 (which overshoots) pushes through the shell at 3 levels.
PIERCED = "POLYGON((0 0, 10 0, 10 6, 0 6, 0 0), (2 2, 8 2, 9.9 0.1, 2 2))"


def test_a_coverage_stays_valid_as_the_python_package_keeps_it(sql):
    """A polygon that smoothing would make invalid comes out valid from the coverage function, equal to
    the Python package's (its default ``on_invalid="reduce"``) bit for bit; ``circlecut_smooth``, as
    ``ST_ChaikinSmoothing``, keeps it as made (``circlecut.subdivide`` of each ring), which is not."""
    from circlecut.integrations import shapely as geo

    polygon = shapely.from_wkt(PIERCED)
    kept, expected = geo.smooth(polygon, "dlg4", 3, on_invalid="keep"), geo.smooth(polygon, "dlg4", 3)
    assert not kept.is_valid and expected.is_valid
    together = geometry(
        sql,
        f"(SELECT circlecut_smooth_coverage(geom, 'dlg4', 3) OVER () FROM (SELECT ST_GeomFromText('{PIERCED}') "
        "AS geom) AS t)",
    )
    assert together.is_valid
    for got, want in zip(rings_of(together), rings_of(expected), strict=True):
        np.testing.assert_array_equal(got, want)
    alone = geometry(sql, f"circlecut_smooth(ST_GeomFromText('{PIERCED}'), 'dlg4', 3)")
    for got, want in zip(rings_of(alone), rings_of(kept), strict=True):
        np.testing.assert_array_equal(got, want)


def test_a_coverage_by_partitions_nulls_and_errors(sql):
    sql(GRID + "INSERT INTO grid VALUES (100, NULL);")
    by_halves = (
        "SELECT count(*), count(g) FROM (SELECT circlecut_smooth_coverage(geom, 'chaikin', 2) "
        "OVER (PARTITION BY id / 50) AS g FROM grid) AS s;"
    )
    assert sql(by_halves) == "101|100"
    with pytest.raises(RuntimeError, match=r"22023.*unknown scheme"):
        sql("\\set VERBOSITY verbose\nSELECT circlecut_smooth_coverage(geom, 'nope') OVER () FROM grid;")
    assert sql("SELECT 1;") == "1"


@pytest.mark.slow
def test_world_atlas_countries_stay_valid_and_keep_every_shared_border(sql):
    """The 177 countries of world-atlas (1:110m, from npm), loaded with ST_GeomFromGeoJSON: smoothed as a
    coverage, no country becomes invalid (five are invalid in the data itself, and stay so), and every
    pair of neighbours still shares a border."""
    import json

    import realdata

    features = [f for f in realdata.countries("110m")["features"] if f["geometry"]]
    values = ",".join(f"({i}, ST_GeomFromGeoJSON('{json.dumps(f['geometry'])}'))" for i, f in enumerate(features))
    sql(f"DROP TABLE IF EXISTS world; CREATE TABLE world (id int, geom geometry); INSERT INTO world VALUES {values};")
    invalid = "SELECT coalesce(string_agg(id::text, ',' ORDER BY id), '') FROM {} WHERE NOT ST_IsValid({})"
    smoothed = "(SELECT id, circlecut_smooth_coverage(geom, 'lian4', 3) OVER () AS g FROM world) AS s"
    assert sql(invalid.format(smoothed, "g")) == sql(invalid.format("world", "geom"))
    shares = "ST_Length(ST_Intersection(ST_Boundary({0}.{1}), ST_Boundary({2}.{1}))) > 0"
    neighbours = sql(
        f"WITH s AS (SELECT id, circlecut_smooth_coverage(geom, 'lian4', 3) OVER () AS g FROM world), "
        "p AS (SELECT a.id AS a, b.id AS b FROM world a JOIN world b "
        f"ON a.id < b.id AND {shares.format('a', 'geom', 'b')}) "
        f"SELECT count(*), count(*) FILTER (WHERE {shares.format('sa', 'g', 'sb')}) "
        "FROM p JOIN s AS sa ON sa.id = p.a JOIN s AS sb ON sb.id = p.b;"
    )
    pairs, kept = neighbours.split("|")
    assert int(pairs) > 300 and kept == pairs


def test_the_examples_of_docs_postgres_run(sql):
    import re
    from pathlib import Path

    text = (Path(__file__).parents[1] / "docs" / "postgres.md").read_text()
    block = re.search(r"```sql\n(.*?)```", text, re.S).group(1)
    sql(
        GRID
        + "DROP TABLE IF EXISTS roads, parcels, countries; "
        + f"CREATE TABLE roads AS SELECT ST_GeomFromText('{LINE}') AS geom; "
        + "CREATE TABLE parcels AS SELECT geom FROM grid; "
        + "CREATE TABLE countries AS SELECT id, id % 3 AS region, geom FROM grid;"
    )
    statements = [s.strip() for s in re.sub(r"--[^\n]*", "", block).split(";") if s.strip()]
    assert len(statements) >= 8
    for statement in statements:
        if not statement.startswith("CREATE EXTENSION"):  # the fixture made it
            assert sql(statement + ";"), statement


def arc_points(sql, expression):
    """The control points of a curved geometry in order (ST_DumpPoints), each read back exactly."""
    rows = sql(f"SELECT ST_X(geom), ST_Y(geom) FROM ST_DumpPoints({expression});").splitlines()
    return np.array([[float(v) for v in row.split("|")] for row in rows])


def test_arcs_are_the_python_package_s_and_postgis_reads_them(sql):
    triangle = "ST_GeomFromText('POLYGON((0 0, 4 0, 0 3, 0 0))', 4326)"
    kind = sql(f"SELECT ST_GeometryType(circlecut_arcs({triangle}, 1e-6)), ST_SRID(circlecut_arcs({triangle}, 1e-6));")
    assert kind == "ST_CurvePolygon|4326"
    on_circle = arc_points(sql, f"circlecut_arcs({triangle}, 1e-6)")
    assert np.abs(np.hypot(*(on_circle - 1).T) - 1).max() < 1e-12  # the incircle, as arcs
    for name, tolerance in [("lian4", 1e-3), ("chaikin", 1e-2), ("incircle_spline", 1e-4)]:
        ring = np.asarray(shapely.from_wkt(POLYGON).exterior.coords)[:-1]
        spline = circlecut.scheme(name).arcs(ring, tolerance)
        got = arc_points(sql, f"ST_ExteriorRing(circlecut_arcs(ST_GeomFromText('{POLYGON}'), {tolerance}, '{name}'))")
        # Each arc by its start, its midpoint and its end; a straight run by its points.
        expected = []
        for k in range(len(spline)):
            if k == 0 or spline.is_arc[k] != spline.is_arc[k - 1]:
                expected.append(spline.starts[k])
            if spline.is_arc[k]:
                expected.append(spline.midpoints()[k])
            expected.append(spline.starts[0] if k == len(spline) - 1 else spline.ends[k])
        np.testing.assert_allclose(got, np.array(expected), rtol=0, atol=1e-12)
        # PostGIS reads the curves: a valid polygon within the tolerance of the smooth curve.
        smooth = f"circlecut_smooth(ST_GeomFromText('{POLYGON}'), '{name}', 10)"
        curved = f"ST_CurveToLine(circlecut_arcs(ST_GeomFromText('{POLYGON}'), {tolerance}, '{name}'), 1e-6, 1, 1)"
        valid, distance = sql(f"SELECT ST_IsValid({curved}), ST_HausdorffDistance({curved}, {smooth});").split("|")
        assert valid == "t" and float(distance) <= tolerance, (name, distance)
    line = sql(f"SELECT ST_GeometryType(circlecut_arcs(ST_GeomFromText('{LINE}'), 1e-3));")
    assert line in ("ST_CompoundCurve", "ST_CircularString")
    multi = "ST_GeomFromText('MULTIPOLYGON(((0 0, 10 0, 10 6, 0 6, 0 0)))')"
    assert sql(f"SELECT ST_AsText(circlecut_arcs({multi}, 1e-2, 'chaikin', 60));") == (
        "MULTISURFACE(CURVEPOLYGON(COMPOUNDCURVE((0 0,10 0,10 6,0 6,0 0))))"  # every corner kept: straight
    )
    for bad, message in [("NULL", "need a tolerance"), ("0", "tolerance"), ("'NaN'", "tolerance")]:
        with pytest.raises(RuntimeError, match="22023") as error:
            sql(f"\\set VERBOSITY verbose\nSELECT circlecut_arcs(ST_GeomFromText('{LINE}'), {bad});")
        assert message in str(error.value)
