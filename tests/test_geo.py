"""Shapely geometries, GeoSeries and GeoDataFrames: the same kinds out, smoothed in one batch per kind."""

import warnings

import numpy as np
import pytest

geopandas = pytest.importorskip("geopandas")
shapely = pytest.importorskip("shapely")

from shapely import (
    GeometryCollection,
    LinearRing,
    LineString,
    MultiLineString,
    MultiPolygon,
    Point,
    Polygon,
)

import circlecut
from circlecut.integrations import shapely as geo

OUTER = [(0, 0), (10, 0), (12, 6), (5, 9), (-1, 5)]
HOLE = [(3, 3), (3, 5), (6, 5), (6, 3)]  # clockwise
COUNTRY = Polygon(OUTER, [HOLE])
ISLANDS = MultiPolygon([Polygon([(20, 0), (24, 0), (22, 3)]), Polygon([(30, 0), (33, 1), (31, 4), (29, 2)])])
with warnings.catch_warnings():
    warnings.simplefilter("ignore", RuntimeWarning)  # shapely warns on building a line with a NaN
    NAN_LINE = LineString([(0, 0), (1, np.nan), (2, 2)])
RIVER = LineString([(0, -2), (4, -1), (8, -3), (12, -2)])


def ring_coords(ring):
    return np.asarray(ring.coords)[:-1]


def test_a_polygon_with_a_hole_is_smoothed_ring_by_ring_as_the_core_would():
    out = geo.smooth(COUNTRY, "lian4", 3)
    assert out.geom_type == "Polygon" and len(out.interiors) == 1
    assert np.array_equal(ring_coords(out.exterior), circlecut.subdivide(OUTER, "lian4", 3))
    assert np.array_equal(ring_coords(out.interiors[0]), circlecut.subdivide(HOLE, "lian4", 3))
    assert out.exterior.is_ccw == COUNTRY.exterior.is_ccw and out.interiors[0].is_ccw == COUNTRY.interiors[0].is_ccw
    line = geo.smooth(RIVER, "lian4", 2)
    assert np.array_equal(np.asarray(line.coords), circlecut.subdivide(RIVER.coords, "lian4", 2, closed=False))


def test_lian4_keeps_a_square_tangent_to_its_incircle():
    disc = ring_coords(geo.smooth(Polygon([(0, 0), (2, 0), (2, 2), (0, 2)]), "lian4", 8).exterior)
    edges = np.roll(disc, -1, axis=0) - disc
    # Distance from the centre (1, 1) to every edge's line: the incircle's radius.
    to_centre = 1 - disc
    distance = np.abs(edges[:, 0] * to_centre[:, 1] - edges[:, 1] * to_centre[:, 0]) / np.hypot(*edges.T)
    assert np.abs(distance - 1).max() < 1e-14


def test_mixed_arrays_keep_every_kind_and_pass_the_rest_through():
    geoms = [
        COUNTRY,
        ISLANDS,
        RIVER,
        MultiLineString([RIVER, [(0, 0), (1, 1)]]),
        Point(1, 2),
        None,
        Polygon(),
        GeometryCollection([Point(0, 0), RIVER]),
        LinearRing(HOLE),
    ]
    out = geo.smooth(geoms, "chaikin", 2)
    assert isinstance(out, np.ndarray) and len(out) == len(geoms)
    assert [None if g is None else g.geom_type for g in out] == [None if g is None else g.geom_type for g in geoms]
    assert out[4].equals(geoms[4]) and out[5] is None and out[6].is_empty
    assert len(out[1].geoms) == 2 and len(out[1].geoms[0].exterior.coords) == 3 * 4 + 1
    assert np.array_equal(np.asarray(out[7].geoms[1].coords), np.asarray(out[2].coords))
    assert np.array_equal(ring_coords(out[8]), circlecut.subdivide(HOLE, "chaikin", 2))


def test_geoseries_and_geodataframes_keep_index_crs_name_and_columns():
    series = geopandas.GeoSeries([COUNTRY, ISLANDS, RIVER], index=["a", "b", "c"], crs="EPSG:3857", name="shape")
    out = geo.smooth(series, "lian4", 2)
    assert isinstance(out, geopandas.GeoSeries) and out.crs == series.crs and out.name == "shape"
    assert out.index.tolist() == ["a", "b", "c"]
    assert out["a"].equals(geo.smooth(COUNTRY, "lian4", 2))
    frame = geopandas.GeoDataFrame({"name": ["x", "y", "z"], "pop": [1, 2, 3]}, geometry=list(series), crs="EPSG:4326")
    smoothed = geo.smooth(frame, "lian4", 2, keep_corners=100)
    assert isinstance(smoothed, geopandas.GeoDataFrame) and smoothed.crs == frame.crs
    assert smoothed[["name", "pop"]].equals(frame[["name", "pop"]])
    assert frame.geometry.iloc[0].equals(COUNTRY)  # the input is not changed
    assert len(smoothed.geometry.iloc[0].exterior.coords) > len(COUNTRY.exterior.coords)


def test_one_native_call_whatever_the_number_of_geometries(monkeypatch):
    from circlecut import pipeline

    calls = []
    real = pipeline._native.smooth_collection

    def counting(scheme, collection, *args):
        calls.append(collection.curves)
        return real(scheme, collection, *args)

    monkeypatch.setattr(pipeline._native, "smooth_collection", counting)
    geoms = [COUNTRY] * 500 + [RIVER] * 300 + [ISLANDS] * 200
    # Each copy shares every vertex with the others: without topology, every ring and line is a curve.
    geo.smooth(geoms, "lian4", 2, topology=False)
    assert calls == [300 + 500 * 2 + 200 * 2]  # lines and rings (country: 2, islands: 2) in one call


def test_tolerance_and_max_segment_choose_the_levels_per_curve():
    out = geo.smooth(RIVER, "lian4", max_segment=0.5)
    assert np.hypot(*np.diff(np.asarray(out.coords), axis=0).T).max() <= 0.5


@pytest.mark.parametrize(
    "obj, message",
    [
        (LineString([(0, 0, 1), (1, 1, 1)]), "geometry 0: has z coordinates"),
        (
            geopandas.GeoSeries([COUNTRY, NAN_LINE], index=["ok", "bad"]),
            "geometry 'bad': point 1 has a non-finite coordinate",
        ),
        ([COUNTRY, "not a geometry"], "expected a shapely geometry"),
        (42, "expected a shapely geometry"),
    ],
)
def test_bad_geometries_are_named(obj, message):
    with pytest.raises(circlecut.InputError, match=message):
        geo.smooth(obj, "lian4", 2)


def test_a_geodataframe_in_one_call_with_corners_kept_and_levels_by_tolerance():
    frame = geopandas.GeoDataFrame(
        {"name": ["country", "islands", "river"]}, geometry=[COUNTRY, ISLANDS, RIVER], crs="EPSG:3857"
    )
    out = geo.smooth(frame, "lian4", tolerance=0.01, keep_corners=100)
    assert out.crs == frame.crs and out["name"].tolist() == ["country", "islands", "river"]
    expected = circlecut.subdivide(OUTER, "lian4", tolerance=0.01, keep_corners=100)
    assert np.array_equal(ring_coords(out.geometry.iloc[0].exterior), expected)
    line = circlecut.subdivide(RIVER.coords, "lian4", closed=False, tolerance=0.01, keep_corners=100)
    assert np.array_equal(np.asarray(out.geometry.iloc[2].coords), line)
