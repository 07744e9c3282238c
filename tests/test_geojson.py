"""GeoJSON in and out: every curve smoothed as the core would, the rest of the document kept."""

import copy
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import circlecut
from circlecut import smooth as geojson_smooth


def ring(centre, radius, n, clockwise=False, wobble=0.15):
    t = np.linspace(0, 2 * math.pi, n, endpoint=False) * (-1 if clockwise else 1)
    r = radius * (1 + wobble * np.sin(5 * t))
    pts = np.column_stack([centre[0] + r * np.cos(t), centre[1] + r * np.sin(t)]).tolist()
    return pts + pts[:1]


def signed_area(positions):
    p = np.asarray(positions)
    return 0.5 * np.sum(p[:-1, 0] * p[1:, 1] - p[1:, 0] * p[:-1, 1])


COUNTRY = {
    "type": "FeatureCollection",
    "name": "countries",
    "crs_note": "a foreign member, kept",
    "features": [
        {
            "type": "Feature",
            "id": "ALB",
            "properties": {"name": "Mainland", "pop": 1.5e6},
            "geometry": {"type": "Polygon", "coordinates": [ring((0, 0), 10, 40), ring((2, 1), 2, 12, clockwise=True)]},
        },
        {
            "type": "Feature",
            "id": 2,
            "properties": {"name": "Islands"},
            "bbox": [20, -5, 45, 5],
            "geometry": {"type": "MultiPolygon", "coordinates": [[ring((25, 0), 3, 9)], [ring((40, 0), 4, 11)]]},
        },
        {
            "type": "Feature",
            "properties": {"kind": "river"},
            "geometry": {
                "type": "MultiLineString",
                "coordinates": [[[0, 0], [3, 1], [5, 4], [9, 5]], [[1, 1], [2, 2]]],
            },
        },
        {"type": "Feature", "properties": {"kind": "city"}, "geometry": {"type": "Point", "coordinates": [1.0, 2.0]}},
        {"type": "Feature", "properties": None, "geometry": None},
    ],
}


def test_every_ring_and_line_is_smoothed_as_the_core_would():
    before = copy.deepcopy(COUNTRY)
    out = geojson_smooth(COUNTRY, "lian4", 3)
    assert before == COUNTRY  # the input is not changed
    polygon = out["features"][0]["geometry"]["coordinates"]
    for smoothed, original in zip(polygon, COUNTRY["features"][0]["geometry"]["coordinates"]):
        assert smoothed[0] == smoothed[-1]  # still closed
        expected = circlecut.subdivide(original[:-1], "lian4", 3).tolist()
        assert smoothed[:-1] == expected
        assert np.sign(signed_area(smoothed)) == np.sign(signed_area(original))  # orientation kept
    lines = out["features"][2]["geometry"]["coordinates"]
    assert lines[0] == circlecut.subdivide([[0, 0], [3, 1], [5, 4], [9, 5]], "lian4", 3, closed=False).tolist()
    assert lines[0][0] == [0, 0] and lines[0][-1] == [9, 5]
    islands = out["features"][1]["geometry"]["coordinates"]
    assert [len(p[0]) for p in islands] == [9 * 8 + 1, 11 * 8 + 1]


def test_everything_else_of_the_document_is_kept():
    out = geojson_smooth(COUNTRY, "chaikin", 1)
    assert out["name"] == "countries" and out["crs_note"] == COUNTRY["crs_note"]
    for a, b in zip(out["features"], COUNTRY["features"]):
        assert {k: v for k, v in a.items() if k != "geometry"} == {k: v for k, v in b.items() if k != "geometry"}
    assert out["features"][3]["geometry"] == COUNTRY["features"][3]["geometry"]
    assert out["features"][4]["geometry"] is None
    assert "_circlecut_single" not in json.dumps(out)


def test_single_geometries_and_text_and_collections():
    line = {"type": "LineString", "coordinates": [[0, 0], [1, 1], [2, 0]]}
    assert geojson_smooth(json.dumps(line), "chaikin", 1)["coordinates"] == [
        [0, 0],
        [0.25, 0.25],
        [0.75, 0.75],
        [1.25, 0.75],
        [1.75, 0.25],
        [2, 0],
    ]
    collection = {"type": "GeometryCollection", "geometries": [line, {"type": "Point", "coordinates": [5, 5]}]}
    out = geojson_smooth(collection, "chaikin", 1)
    assert len(out["geometries"][0]["coordinates"]) == 6 and out["geometries"][1]["coordinates"] == [5, 5]


@pytest.mark.parametrize(
    "document,message",
    [
        (
            {
                "type": "FeatureCollection",
                "features": [
                    COUNTRY["features"][0],
                    {"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [0, 1]]]}},
                ],
            },
            "feature 1: Polygon ring 0: a ring needs at least 4 positions",
        ),
        (
            {"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [0, 1], [1, 1]]]}},
            "feature: Polygon ring 0: a ring must end at its first position",
        ),
        (
            {"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": {"type": "Hexagon"}}]},
            'feature 0: unknown geometry type "Hexagon"',
        ),
        ({"type": "LineString", "coordinates": [[0, 0, 1], [1, 1, 1]]}, "position 0 has 3 coordinates"),
        ({"type": "LineString", "coordinates": [[0, 0], ["a", 1]]}, "position 1 must be an array of numbers"),
        ({"type": "LineString", "coordinates": [[0, 0], [1, 1], [True, 1]]}, "position 2 must be an array of numbers"),
        ({"type": "LineString", "coordinates": [[0, 0], [1, None]]}, "position 1 must be an array of numbers"),
        ({"type": "LineString", "coordinates": [[0, 0], 5]}, "position 1 must be an array of numbers"),
        ({"type": "LineString", "coordinates": [[0, 0], [1]]}, "position 1 has 1 coordinates"),
        ({"type": "LineString", "coordinates": [[0, 0]]}, "a line needs at least 2 positions"),
        (
            {
                "type": "FeatureCollection",
                "features": [
                    {
                        "type": "Feature",
                        "geometry": {
                            "type": "MultiPolygon",
                            "coordinates": [[ring((0, 0), 1, 5)], [[[0, 0], [1, 0], [1e400, 1], [0, 0]]]],
                        },
                    }
                ],
            },
            "feature 0: MultiPolygon polygon 1 ring 0: point 2 has a non-finite coordinate",
        ),
        ({"type": "FeatureCollection"}, 'a FeatureCollection needs "features"'),
        ([1, 2], "the document must be an object"),
        ('{"type": ', "GeoJSON: Expecting value"),
    ],
)
def test_bad_geojson_names_the_feature_and_the_problem(document, message):
    with pytest.raises(circlecut.InputError, match=message.replace("[", r"\[").replace("(", r"\(").replace(")", r"\)")):
        geojson_smooth(document, "lian4", 2)


EXE = Path(sys.executable).with_name("circlecut")


def test_cli_smooths_a_feature_collection_file_and_refuses_bad_ones(tmp_path):
    source = tmp_path / "countries.geojson"
    source.write_text(json.dumps(COUNTRY))
    target = tmp_path / "smooth.geojson"
    result = subprocess.run(
        [str(EXE), "smooth", str(source), "-o", str(target), "--levels", "2"], capture_output=True, text=True
    )
    assert result.returncode == 0, result.stderr
    assert json.loads(target.read_text()) == geojson_smooth(COUNTRY, "lian4", 2)
    bad = tmp_path / "bad.geojson"
    bad.write_text(json.dumps({"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0]]]}}))
    result = subprocess.run(
        [str(EXE), "smooth", str(bad), "-o", str(tmp_path / "out.geojson")], capture_output=True, text=True
    )
    assert result.returncode == 2 and "feature: Polygon ring 0" in result.stderr
    assert not (tmp_path / "out.geojson").exists()
    assert sorted(os.listdir(tmp_path)) == ["bad.geojson", "countries.geojson", "smooth.geojson"]


def test_a_feature_collection_with_corners_kept_and_levels_by_tolerance():
    out = geojson_smooth(COUNTRY, "lian4", tolerance=0.01, keep_corners=100)
    for smoothed, original in zip(
        out["features"][0]["geometry"]["coordinates"], COUNTRY["features"][0]["geometry"]["coordinates"]
    ):
        expected = circlecut.subdivide(original[:-1], "lian4", tolerance=0.01, keep_corners=100)
        assert smoothed[:-1] == expected.tolist() and smoothed[0] == smoothed[-1]
    river = out["features"][2]["geometry"]["coordinates"][0]
    assert (
        river
        == circlecut.subdivide(
            [[0, 0], [3, 1], [5, 4], [9, 5]], "lian4", closed=False, tolerance=0.01, keep_corners=100
        ).tolist()
    )
    with pytest.raises(circlecut.InputError, match="not both"):
        geojson_smooth(COUNTRY, "lian4", 3, tolerance=0.01)
