"""SVG and DXF in and out, conversions between every pair of formats, `circlecut info`, the progress
bar and the CLI's help."""

import io
import json
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import circlecut
from circlecut import cli, formats, smooth_curves
from circlecut.document import Curve
from circlecut.formats.files import read_text
from circlecut.formats.svg import SvgDocument

#: The formats circlecut reads and writes; G-code and WKT it only writes.
FORMATS = tuple(name for name, f in formats.FORMATS.items() if f.reads)
WRITTEN_ONLY = tuple(name for name, f in formats.FORMATS.items() if not f.reads)


def load(fmt, text):
    return formats.read(text, fmt)


def render(fmt, curves):
    return formats.FORMATS[fmt].write_curves(curves, formats.WriteSettings())


EXE = Path(sys.executable).with_name("circlecut")
NS = {"svg": "http://www.w3.org/2000/svg"}

# A drawing with nested transforms, every kind of shape, and elements that must be left alone.
DRAWING = """<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"
     width="400" height="300" viewBox="0 0 400 300">
  <title>shapes</title>
  <style>.leaf { fill: green }</style>
  <defs><path id="marker-shape" d="M0,0 L4,2 L0,4 Z"/></defs>
  <g id="layer" transform="translate(100 50) scale(2)" inkscape:label="Layer 1">
    <polygon id="tri" class="leaf" points="0,0 40,0 0,30"/>
    <g transform="rotate(30)">
      <rect id="box" x="10" y="10" width="30" height="20" stroke="black" fill="none"/>
    </g>
  </g>
  <polyline id="zigzag" points="10,250 40,220 70,250 100,220" transform="matrix(1 0 0.5 1 0 0)"
            fill="none" stroke="blue"/>
  <path id="two" d="M300,50 L350,50 C360,80 330,100 300,90 Z m10,100 l20,0 l0,20" stroke="red"/>
  <circle cx="20" cy="20" r="10"/>
  <text x="5" y="295">kept as it is</text>
</svg>
"""


def world(points, *matrices):
    """Points mapped by SVG matrices (a, b, c, d, e, f), innermost first."""
    p = np.asarray(points, dtype=float)
    for a, b, c, d, e, f in matrices:
        p = np.column_stack([a * p[:, 0] + c * p[:, 1] + e, b * p[:, 0] + d * p[:, 1] + f])
    return p


def rotation(degrees):
    t = math.radians(degrees)
    return (math.cos(t), math.sin(t), -math.sin(t), math.cos(t), 0, 0)


LAYER = (2, 0, 0, 2, 100, 50)


def test_svg_shapes_become_curves_in_the_coordinates_they_are_drawn_in():
    doc = SvgDocument(DRAWING, curves="endpoints")
    by_name = {c.where: c for c in doc.curves}
    assert sorted(by_name) == ["path#two subpath 0", "path#two subpath 1", "polygon#tri", "polyline#zigzag", "rect#box"]
    assert np.allclose(by_name["polygon#tri"].points, world([[0, 0], [40, 0], [0, 30]], LAYER), atol=1e-12)
    box = world([[10, 10], [40, 10], [40, 30], [10, 30]], rotation(30), LAYER)
    assert np.allclose(by_name["rect#box"].points, box, atol=1e-12) and by_name["rect#box"].closed
    zigzag = world([[10, 250], [40, 220], [70, 250], [100, 220]], (1, 0, 0.5, 1, 0, 0))
    assert np.allclose(by_name["polyline#zigzag"].points, zigzag) and not by_name["polyline#zigzag"].closed
    # With curves="endpoints" a cubic segment counts by its end point; the relative subpath continues
    # from the first's start.
    assert by_name["path#two subpath 0"].points.tolist() == [[300, 50], [350, 50], [300, 90]]
    assert by_name["path#two subpath 0"].closed and not by_name["path#two subpath 1"].closed
    assert by_name["path#two subpath 1"].points.tolist() == [[310, 150], [330, 150], [330, 170]]
    # By default the cubic is flattened: its points lie on it, between its ends.
    flat = {c.where: c for c in SvgDocument(DRAWING).curves}["path#two subpath 0"].points
    assert len(flat) > 3 and flat[:2].tolist() == [[300, 50], [350, 50]] and flat[-1].tolist() == [300, 90]


def test_smoothed_svg_keeps_the_document_and_draws_each_curve_where_it_was():
    doc = SvgDocument(DRAWING)
    originals = [c.points.copy() for c in doc.curves]
    closed = [c.closed for c in doc.curves]
    smooth_curves(doc.curves, "lian4", 3)
    text = doc.write()
    root = ET.fromstring(text)
    assert root.find("svg:title", NS).text == "shapes" and root.find("svg:circle", NS) is not None
    assert root.find("svg:defs/svg:path", NS).get("d") == "M0,0 L4,2 L0,4 Z"  # defs untouched
    assert root.find("svg:text", NS).text == "kept as it is" and root.find("svg:style", NS) is not None
    assert "inkscape:label" in text and "ns0:" not in text
    tri = root.find(".//svg:path[@id='tri']", NS)
    assert tri.get("class") == "leaf" and tri.get("points") is None
    assert root.find(".//svg:path[@id='zigzag']", NS).get("transform") == "matrix(1 0 0.5 1 0 0)"
    assert root.find(".//svg:g[@id='layer']", NS).get("transform") == "translate(100 50) scale(2)"
    assert not root.findall(".//svg:polygon", NS) and not root.findall(".//svg:rect", NS)
    # Read back with its transforms, each curve is what the core makes of the original.
    again = SvgDocument(text)
    assert len(again.curves) == len(originals)
    for curve, original, is_closed in zip(again.curves, originals, closed):
        expected = circlecut.subdivide(original, "lian4", 3, closed=is_closed)
        assert curve.closed == is_closed
        assert np.abs(curve.points - expected).max() <= 1e-12 * np.abs(expected).max()


def test_curved_segments_flatten_to_the_tolerance():
    arc = '<svg xmlns="http://www.w3.org/2000/svg"><path d="M10,0 A10,10 0 0 1 0,10"/></svg>'
    assert SvgDocument(arc, curves="endpoints").curves[0].points.tolist() == [[10, 0], [0, 10]]
    for tolerance in (0.5, 0.01):
        points = SvgDocument(arc, flatten_tolerance=tolerance).curves[0].points
        assert np.allclose(np.hypot(*points.T), 10, atol=1e-9)  # on the arc
        chords = (points[:-1] + points[1:]) / 2
        assert (10 - np.hypot(*chords.T)).max() <= tolerance  # the pieces stay within the tolerance
    assert len(SvgDocument(arc, flatten_tolerance=0.01).curves[0].points) > len(SvgDocument(arc, 0.5).curves[0].points)


CURVES = [
    Curve(np.array([[0.0, 0.0], [4.0, 0.0], [1.0, 3.0]]), True),
    Curve(np.array([[0.5, 0.25], [1.0, 1.0], [2.0, 0.5], [3.0, 1.5]]), False),
]


@pytest.mark.parametrize("fmt", FORMATS)
def test_every_format_round_trips_curves(fmt):
    text = render(fmt, CURVES)
    back = load(fmt, text).curves
    assert [c.closed for c in back] == [c.closed for c in CURVES] or fmt == "csv"
    for curve, original in zip(back, CURVES):
        assert np.array_equal(np.asarray(curve.points, dtype=float), original.points)


@pytest.mark.parametrize("source", FORMATS)
@pytest.mark.parametrize("target", FORMATS)
def test_the_cli_converts_between_every_pair_of_formats(tmp_path, source, target):
    (tmp_path / f"in.{source}").write_text(render(source, CURVES))
    out = tmp_path / f"out.{target}"
    result = subprocess.run(
        [str(EXE), "smooth", str(tmp_path / f"in.{source}"), "-o", str(out), "--levels", "2", "--scheme", "chaikin"],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stderr
    back = load(target, out.read_text()).curves
    closed = [True, True] if source == "csv" else [True, False]  # CSV has no closed flag: closed by default
    for curve, original, is_closed in zip(back, CURVES, closed):
        expected = circlecut.subdivide(original.points, "chaikin", 2, closed=is_closed)
        assert np.abs(np.asarray(curve.points, dtype=float) - expected).max() <= 1e-12


@pytest.mark.parametrize("source", FORMATS)
@pytest.mark.parametrize("target", WRITTEN_ONLY)
def test_the_cli_writes_the_written_only_formats_from_every_format(tmp_path, source, target):
    (tmp_path / f"in.{source}").write_text(render(source, CURVES))
    out = tmp_path / f"out.{target}"
    command = [str(EXE), "smooth", str(tmp_path / f"in.{source}"), "-o", str(out), "--levels", "2"]
    result = subprocess.run(command, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    text = out.read_text()
    first = circlecut.subdivide(CURVES[0].points, "lian4", 2)
    if target == "wkt":
        assert text.startswith("POLYGON((") and len(text.splitlines()) == 2
        ring = [[float(v) for v in p.split()] for p in text.splitlines()[0][len("POLYGON((") : -2].split(",")]
        np.testing.assert_array_equal(ring[:-1], first)
    else:
        # The closed curve: one move to each point after its start and one back; the open one: to each after its start.
        open_second = source != "csv"  # CSV has no closed flag: closed by default
        second = circlecut.subdivide(CURVES[1].points, "lian4", 2, closed=not open_second)
        moves = [line for line in text.splitlines() if line.startswith("G1 X")]
        assert len(moves) == len(first) + len(second) - int(open_second)
        assert "G17 G90 G21" in text and text.rstrip().endswith("M2")
    # Reading one back is a one-line error, not a guess.
    again = subprocess.run(
        [str(EXE), "smooth", str(out), "-o", str(tmp_path / "x.json")], capture_output=True, text=True
    )
    assert again.returncode == 2 and "written, not read" in again.stderr and "Traceback" not in again.stderr


MALFORMED = {
    "json": '[{"points": [[0, 0], [1, "x"]]}]',
    "csv": "0,0\n1,one\n",
    "geojson": '{"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [0, 1]]]}',
    "svg": '<svg xmlns="http://www.w3.org/2000/svg"><polygon points="0,0 1,0',
    "dxf": "0\nSECTION\n2\nNOT A DRAWING\n",
    "topojson": '{"type": "Topology", "arcs": [[[0, 0]]], "objects": {}}',
}


@pytest.mark.parametrize("fmt", FORMATS)
def test_malformed_input_of_every_format_exits_2_and_writes_nothing(tmp_path, fmt):
    source = tmp_path / f"bad.{fmt}"
    source.write_text(MALFORMED[fmt])
    result = subprocess.run(
        [str(EXE), "smooth", str(source), "-o", str(tmp_path / f"out.{fmt}")], capture_output=True, text=True
    )
    assert result.returncode == 2 and result.stderr.startswith("circlecut: error: ")
    assert "Traceback" not in result.stderr and len(result.stderr.splitlines()) == 1
    assert os.listdir(tmp_path) == [f"bad.{fmt}"]


@pytest.mark.parametrize(
    "svg, message",
    [
        ('<svg xmlns="http://www.w3.org/2000/svg"><rect id="r" width="0" height="3"/></svg>', "rect#r: a rect needs"),
        ('<svg xmlns="http://www.w3.org/2000/svg"><polygon points="0,0 1,zero 1,1"/></svg>', "polygon 0: points"),
        (
            '<svg xmlns="http://www.w3.org/2000/svg"><g transform="scale(0)"><polygon points="0,0 1,0 1,1"/></g></svg>',
            "not invertible",
        ),
        ('<svg xmlns="http://www.w3.org/2000/svg"><rect x="1" y="1" width="50%" height="3"/></svg>', "not an absolute"),
        ("<html/>", "not <svg>"),
    ],
)
def test_bad_svg_names_the_element(svg, message):
    with pytest.raises(circlecut.InputError, match=message):
        SvgDocument(svg)


def test_a_fresh_svg_fits_its_view_box_around_the_curves_with_y_up():
    # svgelements, an independent reader, applies the group's flip: the view box must frame what it draws.
    import svgelements

    text = render("svg", CURVES)
    root = ET.fromstring(text)
    x, y, w, h = map(float, root.get("viewBox").split())
    drawn = [
        np.array([[p.x, p.y] for p in path.as_points()])
        for path in svgelements.SVG.parse(io.StringIO(text), reify=True, width=w, height=h).elements()
        if isinstance(path, svgelements.Path)
    ]
    every = np.vstack(drawn)
    # The viewport is the view box moved to the origin (same size): undo that to compare with the box.
    every += [x, y]
    assert x < every[:, 0].min() and y < every[:, 1].min()
    assert x + w > every[:, 0].max() and y + h > every[:, 1].max()
    assert w < 1.2 * np.ptp(every[:, 0]) + 1
    # y up in the source, so the triangle's apex (1, 3) is drawn above its base (SVG's y points down).
    triangle = drawn[0] + [x, y]
    assert triangle[triangle[:, 1].argmin()].tolist() == [1, -3]
    assert {tuple(p) for p in triangle} == {tuple(p) for p in CURVES[0].points * [1, -1]}
    paths = list(root.iter("{http://www.w3.org/2000/svg}path"))
    assert [p.get("d").endswith("Z") for p in paths] == [True, False]
    assert "y points up" in text


def test_a_fresh_svg_reads_back_in_the_source_coordinates_but_a_hand_made_flip_applies():
    text = render("svg", CURVES)
    assert np.array_equal(load("svg", text).curves[0].points, CURVES[0].points)
    hand_made = text.replace(f' {formats.svg.Y_UP}="up"', "")
    assert np.array_equal(load("svg", hand_made).curves[0].points, CURVES[0].points * [1, -1])


@pytest.mark.parametrize("fmt", ["geojson", "topojson", "json"])
@pytest.mark.parametrize("name", ["in.json", "in.geojson", "in.topojson"])
def test_json_formats_are_told_by_content_whatever_the_name(tmp_path, fmt, name):
    source = tmp_path / name
    source.write_text(render(fmt, CURVES))
    result = subprocess.run(
        [str(EXE), "smooth", str(source), "-o", str(tmp_path / "out.json"), "--levels", "1"],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stderr
    out = json.loads((tmp_path / "out.json").read_text())
    # A .json output keeps the input's format (GeoJSON stays GeoJSON, a topology a topology).
    kind = out.get("type") if isinstance(out, dict) else None
    assert kind == {"geojson": "FeatureCollection", "topojson": "Topology", "json": None}[fmt]
    assert len(load(fmt, json.dumps(out)).curves) == len(CURVES)
    info = subprocess.run([str(EXE), "info", str(source)], capture_output=True, text=True)
    named = formats.format_of(name)
    said = fmt if named == fmt else f"{fmt} (by its content; the name says {named})"
    assert info.stdout.startswith(f"{source}: {said}, "), info.stdout


def test_a_named_output_format_is_kept_and_text_that_is_no_format_says_so():
    geojson = render("geojson", CURVES)
    result = subprocess.run([str(EXE), "smooth", "-", "--to", "json"], input=geojson, capture_output=True, text=True)
    assert result.returncode == 0 and isinstance(json.loads(result.stdout), list)
    result = subprocess.run([str(EXE), "smooth", "-"], input="hello world\n", capture_output=True, text=True)
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr.startswith("circlecut: error: standard input is not GeoJSON, TopoJSON, JSON curves, SVG")
    assert "--from" in result.stderr and len(result.stderr.splitlines()) == 1


def test_dxf_polylines_carry_the_closed_flag():
    import ezdxf

    doc = ezdxf.read(io.StringIO(render("dxf", CURVES)))
    lines = list(doc.modelspace().query("LWPOLYLINE"))
    assert [e.closed for e in lines] == [True, False]
    assert [len(e) for e in lines] == [3, 4]


def test_dxf_r12_polylines_are_read_with_their_closed_flag():
    """R12 drawings (and the editor's DXF export) hold 2-D POLYLINE entities, not LWPOLYLINEs."""
    import ezdxf

    doc = ezdxf.new("R12")
    space = doc.modelspace()
    space.add_polyline2d([(0, 0), (4, 0), (1, 3)], close=True)
    space.add_polyline2d([(0, 0), (1, 1), (2, 0.5)])
    text = io.StringIO()
    doc.write(text)
    curves = load("dxf", text.getvalue()).curves
    assert [c.closed for c in curves] == [True, False]
    assert curves[0].array().tolist() == [[0, 0], [4, 0], [1, 3]]
    assert curves[1].array().tolist() == [[0, 0], [1, 1], [2, 0.5]]


def test_info_counts_curves_vertices_and_points_per_level(tmp_path):
    source = tmp_path / "shapes.json"
    source.write_text(render("json", CURVES))
    result = subprocess.run(
        [str(EXE), "info", str(source), "--scheme", "chaikin", "--levels", "3"], capture_output=True, text=True
    )
    assert result.returncode == 0, result.stderr
    assert "2 curves (1 closed, 1 open), 7 vertices" in result.stdout
    expected = [3 + 4, 6 + 8, 12 + 16, 24 + 32]  # closed doubles; open with kept ends: 2n, then 2(2n) - 2 …
    sizes = [
        sum(circlecut.scheme("chaikin").level_sizes(len(c.points), 3, closed=c.closed)[k] for c in CURVES)
        for k in range(4)
    ]
    assert sizes[0] == expected[0] and sizes[1] == 6 + len(
        circlecut.subdivide(CURVES[1].points, "chaikin", 1, closed=False)
    )
    for level, total in enumerate(sizes):
        assert f"level {level:2d}: {total:>14,d}" in result.stdout


class FakeTerminal(io.StringIO):
    def isatty(self):
        return True


def test_the_progress_bar_shows_after_a_second_on_a_terminal_only():
    now = [0.0]
    terminal = FakeTerminal()
    bar = cli.Progress(stream=terminal, clock=lambda: now[0])
    bar.update(1, 4)
    assert terminal.getvalue() == ""  # fast runs show nothing
    now[0] = 1.5
    bar.update(2, 4)
    bar.close()
    assert "2/4 curves" in terminal.getvalue() and terminal.getvalue().endswith("\n")
    quiet = FakeTerminal()
    muted = cli.Progress(quiet=True, stream=quiet, clock=lambda: now[0] + 5)
    muted.update(3, 4)
    assert quiet.getvalue() == ""
    pipe = io.StringIO()
    cli.Progress(stream=pipe, clock=lambda: now[0] + 5).update(3, 4)
    assert pipe.getvalue() == ""


def test_the_progress_line_covers_reading_and_says_when_a_large_parse_begins(tmp_path):
    now = [0.0]
    terminal = FakeTerminal()
    line = cli.Progress(stream=terminal, clock=lambda: now[0])
    line.read(16_000_000, 300_000_000)
    line.parsing(1000)
    assert terminal.getvalue() == ""  # a fast read shows nothing
    line.parsing(cli.Progress.LARGE)  # a parse that cannot report: said at once
    assert terminal.getvalue().endswith("reading 20 MB: parsing it   ")
    now[0] = 1.5
    line.read(48_000_000, 300_000_000)
    assert "reading 48 of 300 MB" in terminal.getvalue()
    line.read(5_000_000, None)  # standard input: no total
    assert terminal.getvalue().endswith("reading 5 MB   ")
    # read_text tells the bytes read, piece by piece, up to the file's size.
    path = tmp_path / "in.csv"
    path.write_text("0,0\n" * 1000)
    told = []
    assert read_text(str(path), lambda done, total: told.append((done, total))) == "0,0\n" * 1000
    assert told[-1] == (4000, 4000)


def test_every_smooth_option_has_an_example_in_its_help():
    parser = cli._parser()
    smooth = next(a for a in parser._subparsers._group_actions[0].choices.items() if a[0] == "smooth")[1]
    for action in smooth._actions:
        if action.dest != "help":
            assert "e.g." in (action.help or ""), action.dest


def test_corners_and_tolerance_from_the_cli(tmp_path):
    source = tmp_path / "l.json"
    source.write_text(json.dumps({"points": [[0, 0], [3, 0], [3, 3]], "closed": False}))
    result = subprocess.run(
        [str(EXE), "smooth", str(source), "--keep-corners", "60", "--max-segment", "0.2"],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stderr
    points = json.loads(result.stdout)["points"]
    assert [3.0, 0.0] in points and all(p[1] == 0 or p[0] == 3 for p in points)
    result = subprocess.run(
        [str(EXE), "smooth", str(source), "--corners", "1", "--levels", "2"], capture_output=True, text=True
    )
    assert result.returncode == 0 and [3.0, 0.0] in json.loads(result.stdout)["points"]
    result = subprocess.run([str(EXE), "smooth", str(source), "--corners", "5"], capture_output=True, text=True)
    assert result.returncode == 2 and "curve 0: corners: entry 0 is 5" in result.stderr


def test_an_svg_drawing_in_one_command_with_corners_kept_and_levels_by_tolerance(tmp_path):
    source, target = tmp_path / "drawing.svg", tmp_path / "smooth.svg"
    source.write_text(DRAWING)
    result = subprocess.run(
        [str(EXE), "smooth", str(source), "-o", str(target), "--tolerance", "0.05", "--keep-corners", "80"],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stderr
    before, after = SvgDocument(DRAWING).curves, SvgDocument(target.read_text()).curves
    for curve, original in zip(after, before):
        expected = circlecut.subdivide(
            original.points, "lian4", closed=original.closed, tolerance=0.05, keep_corners=80
        )
        assert np.abs(curve.points - expected).max() <= 1e-12 * np.abs(expected).max()
    box = next(c for c in after if c.where == "path#box")  # the rect is a path now
    corners = world([[10, 10], [40, 10], [40, 30], [10, 30]], rotation(30), LAYER)
    for corner in corners:  # the rectangle's right angles stay sharp
        assert np.hypot(*(box.points - corner).T).min() <= 1e-12 * 300


#: A lens of two arcs between the nodes (0, 0) and (4, 0): at 3 levels dlg4 (which overshoots) takes
#: the upper arc below the straight one, 0.016 under it (found by a seeded search and rounded).
LENS = {
    "type": "Topology",
    "arcs": [[[0, 0], [2, 0], [4, 0]], [[4, 0], [3, 0.02], [2, 0.45], [1, 0.33], [0, 0]]],
    "objects": {"lens": {"type": "Polygon", "arcs": [[0, 1]]}},
}


def test_topojson_arcs_are_kept_from_crossing_one_another():
    kept = formats.read(json.dumps(LENS), "topojson")
    circlecut.smooth(kept, "dlg4", 3, on_invalid="keep")
    assert np.asarray(kept.curves[1].points)[1:-1, 1].min() < -0.01
    guarded = formats.read(json.dumps(LENS), "topojson")
    circlecut.smooth(guarded, "dlg4", 3)
    assert np.asarray(guarded.curves[1].points)[1:-1, 1].min() > 0
    with pytest.raises(circlecut.InputError, match=r"arc 0 \(lens: Polygon ring 0\): smoothed, it crosses arc 1"):
        circlecut.smooth(formats.read(json.dumps(LENS), "topojson"), "dlg4", 3, on_invalid="raise")


def test_topojson_rings_that_quantisation_collapsed_are_padded_in_geojson():
    """A ring of one arc of two equal positions, as us-atlas's counties hold a few: written in GeoJSON
    with the 4 positions a ring needs, as topojson-client writes it, so that every reader takes it."""
    topology = {
        "type": "Topology",
        "arcs": [[[0, 0], [4, 0], [4, 4], [0, 0]], [[9, 9], [9, 9]]],
        "objects": {"a": {"type": "MultiPolygon", "arcs": [[[0]], [[1]]]}},
    }
    collection = json.loads(formats.convert(formats.read(json.dumps(topology), "topojson"), "geojson"))
    polygons = collection["features"][0]["geometry"]["coordinates"]
    assert polygons[0][0] == [[0, 0], [4, 0], [4, 4], [0, 0]]
    assert polygons[1][0] == [[9, 9]] * 4


def test_a_drawing_wider_than_a_float64_gets_no_view_box_and_says_so(tmp_path):
    source = tmp_path / "huge.json"
    source.write_text("[[1.7e308, 0], [-1.7e308, 1], [0, 1.7e308]]")
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "circlecut.cli",
            "smooth",
            str(source),
            "-o",
            str(tmp_path / "out.svg"),
            "--levels",
            "0",
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert result.returncode == 2 and "span more than a float64 holds" in result.stderr, result.stderr
    assert not (tmp_path / "out.svg").exists()


@pytest.mark.parametrize("form", ["points", "object", "list"])
def test_json_is_written_in_pieces_that_join_to_the_whole_document(monkeypatch, form):
    # Pieces of two curves and three points: every boundary case of the chunked writer, against
    # json.dumps of the same document (compact, as circlecut writes it).
    from circlecut.formats import jsonpoints

    monkeypatch.setattr(jsonpoints, "CURVES_PER_CHUNK", 2)
    monkeypatch.setattr(jsonpoints, "POINTS_PER_CHUNK", 3)
    rng = np.random.default_rng(7)
    sizes = {"points": [7], "object": [6], "list": [3, 0, 4, 2, 9, 1, 3]}[form]
    curves = [Curve(rng.random((n, 2)) * 10, bool(k % 2), {"id": k}) for k, n in enumerate(sizes)]
    document = jsonpoints.JsonDocument(curves, form)
    pieces = list(document.chunks())
    objects = [{"points": c.points.tolist(), "closed": c.closed, **c.extra} for c in curves]
    whole = {"points": objects[0]["points"], "object": objects[0], "list": objects}[form]
    assert "".join(pieces) == json.dumps(whole, separators=(",", ":")) + "\n"
    assert len(pieces) > 3
    assert formats.convert(document, "json") == "".join(pieces)


def test_geojson_is_written_in_pieces_that_join_to_the_whole_document(monkeypatch):
    from circlecut.formats import geojson

    monkeypatch.setattr(geojson, "FEATURES_PER_CHUNK", 2)
    features = [
        {"type": "Feature", "properties": {"n": k}, "geometry": {"type": "LineString", "coordinates": [[k, 0], [k, 1]]}}
        for k in range(5)
    ]
    data = {"type": "FeatureCollection", "name": "five", "features": features, "bbox": [0, 0, 4, 1]}
    document = geojson.read(json.dumps(data))
    pieces = list(document.chunks())
    # The whole document as Python objects, dumped at once: what the pieces must join to.
    assert len(pieces) > 4 and "".join(pieces) == json.dumps(document.result(), separators=(",", ":")) + "\n"
    back = json.loads("".join(pieces))
    assert back["bbox"] == [0, 0, 4, 1] and back["name"] == "five" and len(back["features"]) == 5


def test_geojson_and_topojson_come_out_the_same_with_orjson_or_the_standard_library(monkeypatch):
    # world-atlas 1:110m countries, as a TopoJSON topology and as GeoJSON, smoothed and written with
    # orjson (the json extra) and again with the standard library alone: the same numbers.
    import realdata
    from circlecut.formats import files

    assert files.fast_json() is not None, "the tests run with the json extra"
    topology = json.dumps(realdata.topology("110m"))
    geojson = json.dumps(realdata.countries("110m"))

    def written() -> list[str]:
        out = []
        for text, fmt in ((topology, "topojson"), (geojson, "geojson")):
            document = formats.read(text, fmt)
            smooth_curves(document.curves, "lian4", 2, shared=True)
            out.append(formats.convert(document, fmt))
        return out

    fast = written()
    monkeypatch.setattr(files, "fast_json", lambda: None)
    plain = written()
    for a, b in zip(fast, plain):
        assert a.endswith("\n") and json.loads(a) == json.loads(b)
    assert len(json.loads(fast[1])["features"]) == len(json.loads(geojson)["features"])


@pytest.mark.parametrize(
    "text",
    [
        '{"a": [1, 2.5, -0.0, 1e-7, 123456789012345678901234567890]}',  # a whole number past 64 bits
        '{"a": [-9223372036854775809, 18446744073709551615, 0.12345678901234567890123]}',  # just past them
        '{"a": NaN}',
        '{"a": "\\ud800"}',  # a lone surrogate
        "[" * 5000 + "]" * 5000,
        '{"a": 1,}',
        '{"a": 1e400}',
        "[1, 2",
    ],
    ids=["big-number", "edge-numbers", "nan", "surrogate", "deep", "trailing-comma", "overflow", "cut-off"],
)
def test_json_is_read_with_orjson_as_the_standard_library_reads_it(monkeypatch, text):
    from circlecut.errors import FormatError
    from circlecut.formats import files

    def outcome():
        try:
            return ("value", files.parse_json(text, "GeoJSON"))
        except FormatError as exc:
            return ("error", str(exc))

    fast = outcome()
    monkeypatch.setattr(files, "fast_json", lambda: None)
    assert fast == outcome()
