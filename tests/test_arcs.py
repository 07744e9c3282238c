"""Arc splines (docs/arcs.md): within the tolerance of the curve both ways, tangent-continuous, few
pieces; the circles of lian4 exact; every writer read back by an independent reader."""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import circlecut
from circlecut.arcs import ArcSpline
from circlecut.paper import shapes as ex
from support import JOINT, joint_allowance, wkt_arcs


def _both_ways(spline: ArcSpline, curve: np.ndarray, closed: bool) -> float:
    """The Hausdorff distance between the spline and a dense polyline, each sampled densely."""
    dense = spline.sample(max_angle=math.radians(0.25), max_step=_diameter(curve) / 4000)
    to_curve = _polyline_distance(dense, curve, closed)
    return max(float(spline.distance(curve).max()), float(to_curve.max()))


def _polyline_distance(points: np.ndarray, line: np.ndarray, closed: bool) -> np.ndarray:
    """Each point's distance to the polyline ``line`` (closed: with its closing segment), exactly.

    The candidates of a point are the segments whose boxes come within ``reach`` of it (an R-tree
    of the boxes); a segment outside is farther than its box, so once a point's nearest candidate
    lies within ``reach`` no other segment is nearer. ``reach`` starts at twice the typical segment
    and grows for the points that found none within it."""
    import shapely

    a = line if closed else line[:-1]
    b = np.roll(line, -1, 0) if closed else line[1:]
    best = np.full(len(points), np.inf)
    if not len(a) or not len(points):
        return best
    e = b - a
    reach = max(2 * float(np.median(np.hypot(*e.T))), 1e-300)
    low, high = np.minimum(a, b), np.maximum(a, b)
    tree = shapely.STRtree(shapely.box(low[:, 0], low[:, 1], high[:, 0], high[:, 1]))
    todo = np.arange(len(points))
    while todo.size:
        which, segment = tree.query(shapely.points(points[todo]), predicate="dwithin", distance=reach)
        p, pa, pe = points[todo[which]], a[segment], e[segment]
        t = np.clip(((p - pa) * pe).sum(-1) / np.maximum((pe * pe).sum(-1), 1e-300), 0, 1)
        np.minimum.at(best, todo[which], np.hypot(*(p - (pa + t[:, None] * pe)).T))
        todo = todo[~(best[todo] <= reach)]
        reach *= 4
    return best


def test_the_polyline_distance_of_these_tests_is_the_brute_force_one():
    rng = np.random.default_rng(3)
    for k in range(60):
        line = np.cumsum(rng.normal(size=(int(rng.integers(3, 60)), 2)), 0)
        if k % 3 == 0:
            line = np.round(line)  # axis-parallel and repeated points: boxes of no width
        points = rng.normal(size=(int(rng.integers(1, 80)), 2)) * 5
        for closed in (True, False):
            a, b = (line, np.roll(line, -1, 0)) if closed else (line[:-1], line[1:])
            e = b - a
            t = np.clip(((points[:, None] - a) * e).sum(-1) / np.maximum((e * e).sum(-1), 1e-300), 0, 1)
            brute = np.hypot(*(points[:, None] - (a + t[..., None] * e)).transpose(2, 0, 1)).min(1)
            assert np.abs(_polyline_distance(points, line, closed) - brute).max() <= 1e-12


def _diameter(points: np.ndarray) -> float:
    return float(np.hypot(*(points.max(0) - points.min(0))))


# -- fitting polylines ---------------------------------------------------------------------------------


def test_a_circle_is_two_half_circles_and_a_line_one_segment():
    t = np.linspace(0, 2 * np.pi, 37)[:-1]
    spline = circlecut.arcs.fit(np.c_[3 + 2 * np.cos(t), -1 + 2 * np.sin(t)], 1e-9)
    assert len(spline) == 2 and spline.is_arc.all()
    np.testing.assert_allclose(spline.centres, [[3, -1], [3, -1]], atol=1e-12 * 2)
    np.testing.assert_allclose(spline.radii, [2, 2], rtol=1e-12)
    np.testing.assert_allclose(np.abs(spline.sweeps), [np.pi, np.pi], rtol=1e-15)
    line = np.c_[np.linspace(0, 5, 11), np.linspace(1, -2, 11)]
    straight = circlecut.arcs.fit(line, 1e-9, closed=False)
    assert len(straight) == 1 and not straight.is_arc[0]
    np.testing.assert_array_equal(straight.pieces[0, :4], [0, 1, 5, -2])


@pytest.mark.slow
@settings(max_examples=30, deadline=None)
@given(
    amplitudes=st.lists(st.floats(0.05, 0.6), min_size=3, max_size=3),
    tolerance=st.sampled_from([1e-2, 1e-3, 1e-4]),
    closed=st.booleans(),
)
def test_a_smooth_curve_is_followed_within_the_tolerance_both_ways_and_tangent_continuously(
    amplitudes, tolerance, closed
):
    t = np.linspace(0, 2 * np.pi, 600, endpoint=not closed)[: 600 - int(closed)]
    a, b, c = amplitudes
    r = 1 + a * np.sin(2 * t) + b * np.cos(3 * t) * 0.3 + c * 0.1 * np.sin(5 * t)
    curve = np.c_[r * np.cos(t), r * np.sin(t)]
    assume(np.all(r > 0.1))
    spline = circlecut.arcs.fit(curve, tolerance, closed=closed)
    assert _both_ways(spline, curve, closed) <= tolerance * (1 + 1e-6) + 2 * _sagitta(curve)
    assert spline.tangent_jumps().max(initial=0) <= JOINT
    assert len(spline) < len(curve) / 4


def _sagitta(curve: np.ndarray) -> float:
    # The dense polyline's own chords leave the smooth curve it samples by this much (a bound, κ h²/8).
    h = np.hypot(*np.diff(curve, axis=0).T).max()
    return h * h / 8 * 10


def test_bad_input_is_refused_in_words():
    ring = ex.regular(6)
    for bad in (0, -1, float("nan"), float("inf")):
        with pytest.raises(circlecut.InputError, match="tolerance"):
            circlecut.arcs.fit(ring, bad)
    with pytest.raises(circlecut.NonFiniteError, match="point 2"):
        circlecut.arcs.fit(np.array([[0, 0], [1, 0], [np.nan, 1], [0, 1]]), 0.1)
    with pytest.raises(circlecut.TooFewPointsError):
        circlecut.arcs.fit([[0, 0], [1, 1]], 0.1)
    with pytest.raises(circlecut.InputError, match="tolerance"):
        circlecut.subdivide(ring, "lian4", arcs=True)
    with pytest.raises(circlecut.InputError, match="not both"):
        circlecut.subdivide(ring, "lian4", 3, arcs=True, tolerance=0.1)


# -- the limit curve --------------------------------------------------------------------------------


@settings(max_examples=25, deadline=None)
@given(
    weights=st.lists(st.floats(1.0, 3.0), min_size=3, max_size=8),
    radius=st.floats(0.01, 100),
    centre=st.tuples(st.floats(-50, 50), st.floats(-50, 50)),
)
def test_lian4_on_a_tangential_polygon_is_its_incircle_as_two_arcs(weights, radius, centre):
    # Touch points at gaps below a half turn (weights at most 3:1, at least three): a tangential polygon.
    gaps = 2 * np.pi * np.array(weights) / sum(weights)
    assume(gaps.max() < np.pi - 0.2)
    polygon = ex.tangential(np.cumsum(gaps), centre, radius)
    spline = circlecut.subdivide(polygon, "lian4", arcs=True, tolerance=radius * 1e-6)
    assert len(spline) == 2 and spline.is_arc.all(), spline
    size = max(radius, float(np.abs(polygon).max()))
    assert np.abs(spline.centres - centre).max() <= 1e-12 * size
    assert np.abs(spline.radii - radius).max() <= 1e-12 * size


@pytest.mark.slow
@pytest.mark.parametrize("name", ["lian4", "chaikin", "incircle_spline", "circle_spline", "dlg4"])
@pytest.mark.parametrize("tolerance", [1e-2, 1e-4])
def test_the_limit_curve_is_followed_within_the_tolerance(name, tolerance):
    polygon = ex.QUADRILATERAL
    spline = circlecut.subdivide(polygon, name, arcs=True, tolerance=tolerance)
    limit = circlecut.subdivide(polygon, name, 11)
    assert _both_ways(spline, limit, True) <= tolerance
    assert spline.tangent_jumps().max() <= JOINT
    assert len(spline) < len(limit) / 20


def test_kept_corners_are_the_only_tangent_jumps():
    # A half disc: its two corners kept, its arc smooth.
    t = np.linspace(0, np.pi, 13)
    half_disc = np.c_[np.cos(t), np.sin(t)]
    spline = circlecut.subdivide(half_disc, "lian4", arcs=True, tolerance=1e-3, keep_corners=80)
    jumps = spline.tangent_jumps()
    corners = set(spline.corners)
    assert len(corners) > 0
    smooth = [j for k, j in enumerate(jumps) if (k + 1) % len(spline) not in corners]
    assert max(smooth) <= JOINT
    assert max(jumps) > 0.5  # a corner of the cross, kept


# -- writers, read back by independent readers ------------------------------------------------------


def _doc(tmp_path, name="shape.json"):
    path = tmp_path / name
    path.write_text('[{"points": [[0, 0], [40, 0], [50, 30], [10, 40]], "closed": true}]')
    return path


EXE = Path(sys.executable).with_name("circlecut")


def _cli(*args):
    command = [str(EXE)] if EXE.exists() else [sys.executable, "-m", "circlecut.cli"]
    return subprocess.run(command + [str(a) for a in args], capture_output=True, text=True, timeout=120)


def _reference():
    """The limit curve of _doc's quadrilateral (level 11, within 1e-5 of it)."""
    return circlecut.subdivide(ex.QUADRILATERAL * 10, "lian4", 11)


def test_svg_arcs_are_read_back_by_svgelements(tmp_path):
    import svgelements

    out = tmp_path / "out.svg"
    result = _cli("smooth", _doc(tmp_path), "-o", out, "--arcs", "--tolerance", "0.01")
    assert result.returncode == 0, result.stderr
    # The path data as written (svgelements' document parser would also map the viewBox to a viewport).
    data = next(ET.fromstring(out.read_text()).iter("{http://www.w3.org/2000/svg}path")).get("d")
    path = svgelements.Path(data)
    arcs = [s for s in path if isinstance(s, svgelements.Arc)]
    assert len(arcs) > 4
    samples = np.array(
        [
            [p.x, p.y]
            for s in path
            if not isinstance(s, svgelements.Move)
            for p in (s.point(t) for t in np.linspace(0, 1, 20))
        ]
    )
    reference = _reference()
    assert _polyline_distance(samples, reference, True).max() <= 0.01


@pytest.mark.parametrize("entities", [False, True])
def test_dxf_arcs_are_read_back_by_ezdxf(tmp_path, entities):
    import ezdxf
    from ezdxf import path as ezpath

    out = tmp_path / "out.dxf"
    args = ["smooth", _doc(tmp_path), "-o", out, "--arcs", "--tolerance", "0.01"] + (
        ["--dxf-entities"] if entities else []
    )
    result = _cli(*args)
    assert result.returncode == 0, result.stderr
    doc = ezdxf.readfile(out)
    entities_found = list(doc.modelspace())
    kinds = {e.dxftype() for e in entities_found}
    assert kinds == ({"ARC"} | ({"LINE"} if "LINE" in kinds else set()) if entities else {"LWPOLYLINE"})
    samples = []
    for e in entities_found:
        p = ezpath.make_path(e)
        samples += [[v.x, v.y] for v in p.flattening(0.0005)]
    assert _polyline_distance(np.array(samples), _reference(), True).max() <= 0.01 + 0.0005


@pytest.mark.parametrize("units,code", [(None, 4), ("mm", 4), ("in", 1)])
def test_a_dxf_declares_the_units_its_g_code_would(tmp_path, units, code):
    # $INSUNITS 4 is millimetres, 1 inches (the DXF reference); ezdxf reads it back.
    import ezdxf

    out = tmp_path / "out.dxf"
    result = _cli("smooth", _doc(tmp_path), "-o", out, "--levels", "2", *(["--units", units] if units else []))
    assert result.returncode == 0, result.stderr
    assert ezdxf.readfile(out).header["$INSUNITS"] == code


def test_arcs_a_controller_refuses_or_runs_away_on_are_written_as_lines():
    # The two arcs of the report: R 2.2e10 mm over a sweep of 2e-9 rad (LinuxCNC's planner and grbl
    # make long or full circles of it), and R 0.0012 mm (LinuxCNC: "Zero-radius arc").
    from circlecut.arcs import ArcSpline
    from circlecut.document import Curve
    from circlecut.formats import gcode

    def arc(start, centre, sweep):
        start, centre = np.asarray(start, float), np.asarray(centre, float)
        c, s = math.cos(sweep), math.sin(sweep)
        r = start - centre
        end = centre + [c * r[0] - s * r[1], s * r[0] + c * r[1]]
        return [*start, *end, *centre, sweep]

    flat = arc([0.0, 0.0], [0.0, 2.2e10], 2e-9)  # about 44 mm long
    tiny = arc(flat[2:4], [flat[2] + 0.0012, flat[3]], 1.0)
    fine = arc(tiny[2:4], [tiny[2] + 5.0, tiny[3]], 0.5)
    spline = ArcSpline(np.array([flat, tiny, fine]), closed=False)
    program = gcode.write_curves([Curve(spline.sample(), False, arcs=spline)]).splitlines()
    moves = [line.split()[0] for line in program if line.startswith(("G1 X", "G2", "G3"))]
    assert moves == ["G1", "G1", "G2" if fine[6] < 0 else "G3"], program
    inches = gcode.write_curves([Curve(spline.sample(), False, arcs=spline)], gcode.Machine(units="in")).splitlines()
    # 0.0012 in is above the 0.00005 in a controller takes: an arc in inches.
    assert [line.split()[0] for line in inches if line.startswith(("G1 X", "G2", "G3"))][1] in ("G2", "G3")


def _cut(text: str, sag: float) -> tuple[np.ndarray, np.ndarray | None, np.ndarray]:
    """The path a G-code program cuts (at negative Z), as pygcode's interpreter reads it and this
    test samples it: each G2/G3 around the centre the program gives, at steps whose chords keep
    within ``sag`` of the arc (the end point at the radius the controller measures from the
    start). Also where the cut starts and where the machine ends."""
    import pygcode

    machine = pygcode.Machine()
    cut, start = [], None
    for line in text.splitlines():
        block = pygcode.Line(line).block
        if not block.gcodes:
            continue
        before = np.array(machine.pos.vector, dtype=float)
        machine.process_block(block)
        after = np.array(machine.pos.vector, dtype=float)
        codes = {str(g.word) for g in block.gcodes}
        if {"G02", "G03"} & codes:
            g = next(g for g in block.gcodes if str(g.word) in ("G02", "G03"))
            centre = before[:2] + [g.I or 0.0, g.J or 0.0]
            r0, r1 = np.hypot(*(before[:2] - centre)), np.hypot(*(after[:2] - centre))
            assert abs(r0 - r1) <= 1e-5 * max(1.0, r0)
            a0 = math.atan2(before[1] - centre[1], before[0] - centre[0])
            a1 = math.atan2(after[1] - centre[1], after[0] - centre[0])
            sweep = (a1 - a0) % (2 * math.pi) if str(g.word) == "G03" else -((a0 - a1) % (2 * math.pi))
            step = 2 * math.acos(max(-1.0, 1 - sag / r0)) if sag < r0 else math.pi
            s = np.linspace(0, 1, max(2, math.ceil(abs(sweep) / step) + 1))
            radius = r0 + (r1 - r0) * s  # the spiral a controller makes of a radius mismatch
            cut.append(np.c_[centre[0] + radius * np.cos(a0 + sweep * s), centre[1] + radius * np.sin(a0 + sweep * s)])
        elif "G01" in codes and before[2] == after[2] and after[2] < 0:
            cut.append(np.array([before[:2], after[:2]]))
        if "G01" in codes and after[2] < 0 and start is None:
            start = after[:2]
    return np.vstack(cut), start, np.array(machine.pos.vector[:2], dtype=float)


def test_gcode_is_read_back_by_pygcode_and_ends_where_it_starts(tmp_path):
    pytest.importorskip("pygcode")
    out = tmp_path / "out.gcode"
    result = _cli("smooth", _doc(tmp_path), "-o", out, "--arcs", "--tolerance", "0.01", "--feed", "800")
    assert result.returncode == 0, result.stderr
    text = out.read_text()
    assert "G17 G90 G21" in text and text.rstrip().endswith("M2")
    assert "(within 0.01 of the curves: 6 decimals" in text
    cut, start, end = _cut(text, 1e-5)
    assert start is not None and np.allclose(end, start, atol=0)
    assert _polyline_distance(cut, _reference(), True).max() <= 0.01


def _thin_and_random_cases():
    rng = np.random.default_rng(20261224)
    cases = []
    for aspect in (10, 100, 1000):
        rectangle = np.array([[0, 0], [aspect, 0], [aspect, 1], [0, 1]], dtype=float)
        cases += [pytest.param(rectangle, rel, id=f"1:{aspect}-{rel:g}") for rel in (1e-1, 1e-2, 1e-3, 1e-4, 1e-6)]
    for k in range(6):
        n = int(rng.integers(3, 12))
        angles, radii = np.sort(rng.uniform(0, 2 * np.pi, n)), rng.uniform(0.2, 1, n)
        polygon = np.c_[radii * np.cos(angles), radii * np.sin(angles)] * 40
        cases += [pytest.param(polygon, rel, id=f"random{k}-{rel:g}") for rel in (1e-2, 1e-4, 1e-5)]
    return cases


@pytest.mark.parametrize("polygon, relative", _thin_and_random_cases())
def test_the_written_program_is_within_the_tolerance_of_the_limit_curve(polygon, relative):
    """Thin rectangles (aspect up to 1:1000) and random polygons, T from 1e-1 to 1e-6 of their size:
    the program as the G-code interpreter reads it, sampled here, against a reference within T/20
    of the limit (its level's bound, tests/test_levels.py), both ways: within T − T/20 of it."""
    pytest.importorskip("pygcode")
    from circlecut.document import Curve
    from circlecut.formats import gcode

    tolerance = relative * float(np.ptp(polygon, axis=0).max())
    spline = circlecut.subdivide(polygon, "lian4", arcs=True, tolerance=tolerance)
    reference = circlecut.subdivide(polygon, "lian4", tolerance=tolerance / 10)
    text = gcode.write_curves([Curve(spline.sample(), True, arcs=spline)], gcode.Machine(tolerance=tolerance))
    cut, start, end = _cut(text, tolerance / 1000)
    assert np.array_equal(start, end)
    assert _polyline_distance(cut, reference, True).max() <= tolerance * 0.95
    assert _polyline_distance(reference, cut, False).max() <= tolerance * 0.95
    # Tangent-continuous, but where the tolerance is as wide as the shape (a rectangle 1 wide): a line
    # there and back is within it.
    if tolerance < 0.25:
        assert (spline.tangent_jumps() <= joint_allowance(spline)).all()


@pytest.mark.parametrize("character", ["@", "&", "g", "R"])
@pytest.mark.parametrize("tolerance", [0.5, 0.02])
def test_a_font_glyph_with_kept_corners_is_within_the_tolerance_as_written(character, tolerance):
    """Roboto's glyphs (in font units, 2048 to the em), corners of 30° and more kept: each contour's
    program against its limit curve, as above."""
    pytest.importorskip("pygcode")
    pytest.importorskip("fontTools")
    import realdata
    from circlecut.document import Curve
    from circlecut.formats import gcode

    for contour in realdata.glyph(character):
        spline = circlecut.subdivide(contour, "lian4", arcs=True, tolerance=tolerance, keep_corners=30)
        reference = circlecut.subdivide(contour, "lian4", tolerance=tolerance / 10, keep_corners=30)
        text = gcode.write_curves([Curve(spline.sample(), True, arcs=spline)], gcode.Machine(tolerance=tolerance))
        cut, _, _ = _cut(text, tolerance / 1000)
        assert _polyline_distance(cut, reference, True).max() <= tolerance * 0.95
        assert _polyline_distance(reference, cut, False).max() <= tolerance * 0.95
        corners = set(spline.corners)
        allowed = joint_allowance(spline)
        assert all(
            j <= allowed[k] for k, j in enumerate(spline.tangent_jumps()) if (k + 1) % len(spline) not in corners
        )


@pytest.mark.parametrize(
    "name, text",
    [
        (
            "map.topojson",
            '{"type": "Topology", "arcs": [[[0, 0], [40, 0], [50, 30], [10, 40], [0, 0]]],'
            ' "objects": {"p\\rG0 Z-50\\r(": {"type": "Polygon", "arcs": [[0]]}}}',
        ),
        (
            "drawing.svg",
            '<svg xmlns="http://www.w3.org/2000/svg">'
            '<polygon id="p&#13;G0 Z-50&#13;)" points="0,0 40,0 50,30 10,40"/></svg>',
        ),
    ],
)
def test_names_from_the_input_cannot_put_a_command_into_gcode(tmp_path, name, text):
    """A carriage return in a name would end its comment on some controllers, and the line after it
    would run: G0 Z-50, a rapid plunge. Comments keep printable ASCII only, and no parenthesis."""
    pygcode = pytest.importorskip("pygcode")
    source, out = tmp_path / name, tmp_path / "out.gcode"
    source.write_text(text)
    result = _cli("smooth", source, "-o", out, "--arcs", "--tolerance", "0.01")
    assert result.returncode == 0, result.stderr
    lines = out.read_bytes().split(b"\n")
    assert all(32 <= byte < 127 for line in lines for byte in line), "only printable ASCII"
    comments = [line for line in lines if line.startswith(b"(")]
    assert any(b"G0 Z-50" in line for line in comments)  # the name is kept, as a comment
    for line in lines:
        if line.startswith(b"("):
            assert line.endswith(b")") and line.count(b"(") == line.count(b")") == 1
            assert not pygcode.Line(line.decode()).block.gcodes
    assert not any(b"Z-50" in line for line in lines if not line.startswith(b"("))


def test_a_depth_in_scientific_notation_is_a_number_not_an_option(tmp_path):
    out = tmp_path / "out.gcode"
    result = _cli("smooth", _doc(tmp_path), "-o", out, "--arcs", "--tolerance", "0.01", "--z-cut", "-1e-3")
    assert result.returncode == 0, result.stderr
    assert "G1 Z-0.001 " in out.read_text()


@pytest.mark.parametrize(
    "points, args, message",
    [
        ([[0, 0], [1e-7, 0], [1e-7, 1e-7]], ["--levels", "2"], "smaller than the program's resolution (1e-06 units)"),
        ([[0, 0], [1e10, 0], [1e10, 1e10]], [], "beyond 1e+09 units"),
        (None, ["--feed", "1e-300"], "feed must be at least 1e-06"),
        (None, ["--feed", "1e308"], "feed must be at most 1e+09"),
        (None, ["--z-safe", "2e-7", "--z-cut", "1e-7"], "must be above z-cut (1e-07) as written"),
    ],
)
def test_gcode_refuses_what_its_six_decimals_cannot_write(tmp_path, points, args, message):
    """Checked as written: a feed of 1e-300 would be F0, a curve of 1e-7 a G1 to where it starts,
    and depths 2e-7 and 1e-7 both Z0 (rapid moves at cutting depth). Six decimals are the least a
    program has (more within a fine tolerance)."""
    source, out = _doc(tmp_path), tmp_path / "out.gcode"
    if points is not None:
        source.write_text(json.dumps([{"points": points, "closed": True}]))
    result = _cli("smooth", source, "-o", out, *args)
    assert result.returncode == 2 and message in result.stderr, result.stderr
    assert not out.exists()


def test_wkt_curves_name_every_arc_by_three_points_on_it(tmp_path):
    out = tmp_path / "out.wkt"
    result = _cli("smooth", _doc(tmp_path), "-o", out, "--arcs", "--tolerance", "0.01")
    assert result.returncode == 0, result.stderr
    text = out.read_text().strip()
    assert text.startswith("CURVEPOLYGON(CIRCULARSTRING(") and text.endswith("))")
    coords = np.array(
        [[float(v) for v in p.split()] for p in text[len("CURVEPOLYGON(CIRCULARSTRING(") : -2].split(",")]
    )
    assert len(coords) % 2 == 1 and np.array_equal(coords[0], coords[-1])
    reference = _reference()
    assert _polyline_distance(coords, reference, True).max() <= 0.01


@pytest.mark.postgres
def test_wkt_curves_are_read_back_by_postgis(tmp_path):
    import postgis

    source = tmp_path / "shapes.json"
    # A hairpin kept as a corner (135°, the quadrilateral turns by at most 104°): the straight run
    # before it is one segment, the rest arcs.
    road = [[0, 0], [10, 0], [20, 0], [12, 8], [12, 18], [17, 23]]
    source.write_text(
        json.dumps(
            [
                {"points": (ex.QUADRILATERAL * 10).tolist(), "closed": True},
                {"points": road, "closed": False},
            ]
        )
    )
    out = tmp_path / "out.wkt"
    result = _cli("smooth", source, "-o", out, "--arcs", "--tolerance", "0.01", "--keep-corners", "120")
    assert result.returncode == 0, result.stderr
    lines = out.read_text().splitlines()
    assert lines[0].startswith("CURVEPOLYGON(") and lines[1].startswith("COMPOUNDCURVE((0 0, 20 0, ")
    references = [
        (circlecut.subdivide(ex.QUADRILATERAL * 10, "lian4", 11), True),
        (circlecut.subdivide(road, "lian4", 11, closed=False, keep_corners=120), False),
    ]
    with postgis.server() as sql:
        for line, (reference, closed) in zip(lines, references):
            g = f"ST_GeomFromText('{line}')"
            valid, arcs, text = sql(
                f"SELECT ST_IsValid({g}), ST_HasArc({g}), ST_AsGeoJSON(ST_CurveToLine({g}, 1e-6, 1, 1), 15);"
            ).split("|")
            assert valid == "t" and arcs == "t"
            geometry = json.loads(text)
            points = np.array(geometry["coordinates"][0] if closed else geometry["coordinates"], dtype=float)
            # PostGIS's own linearisation (within 1e-6) against the limit curve (level 11, within 1e-5).
            assert _polyline_distance(points, reference, closed).max() <= 0.01 + 2e-5
            assert _polyline_distance(reference, points, closed).max() <= 0.01 + 2e-5


@pytest.mark.parametrize("target", ["out.geojson", "out.csv", "out.json"])
def test_arcs_into_a_format_without_arcs_is_refused_in_one_line(tmp_path, target):
    result = _cli("smooth", _doc(tmp_path), "-o", tmp_path / target, "--arcs", "--tolerance", "0.01")
    assert result.returncode == 2 and "has no arcs" in result.stderr and "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert not (tmp_path / target).exists()


@pytest.mark.parametrize(
    "args, message",
    [
        (["--arcs"], "needs --tolerance"),
        (["--arcs", "--tolerance", "0"], "tolerance"),
        (["--arcs", "--tolerance", "0.1", "--levels", "3"], "not both"),
        (["--units", "ft"], "invalid choice"),
        (["--feed", "0"], "feed"),
        (["--z-safe", "-2", "--z-cut", "-1"], "z-safe"),
    ],
)
def test_bad_arc_and_machine_options_exit_2_with_one_line(tmp_path, args, message):
    out = tmp_path / "out.gcode"
    result = _cli("smooth", _doc(tmp_path), "-o", out, *args)
    assert result.returncode == 2 and message in result.stderr and "Traceback" not in result.stderr, result.stderr
    assert not out.exists()


# -- maps: shared borders fitted once ---------------------------------------------------------------

TWO_SQUARES = [
    np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]]),
    np.array([[1.0, 0], [2, 0], [2, 1], [1, 1]]),
]


def test_a_reversed_spline_is_the_same_curve_the_other_way():
    spline = circlecut.subdivide(ex.QUADRILATERAL, "lian4", arcs=True, tolerance=1e-3, corners=[0, 2])
    back = spline.reversed()
    assert np.array_equal(back.reversed().pieces, spline.pieces, equal_nan=True)
    assert back.reversed().corners == spline.corners and len(spline.corners) == 2
    assert np.array_equal(back.starts, spline.ends[::-1]) and np.array_equal(back.sweeps, -spline.sweeps[::-1])
    assert back.distance(spline.sample()).max() <= 1e-12 and spline.distance(back.sample()).max() <= 1e-12
    assert np.allclose(np.sort(back.tangent_jumps()), np.sort(spline.tangent_jumps()), atol=1e-12)


def test_a_piece_is_named_by_the_same_midpoint_whichever_way_it_runs():
    """WKT names an arc by its midpoint: two neighbours that run a border in opposite directions must
    write the same numbers for it (evaluated from the start, they differ in the last digits)."""
    spline = circlecut.subdivide(ex.QUADRILATERAL, "lian4", arcs=True, tolerance=1e-3)
    assert np.array_equal(spline.reversed().midpoints()[::-1], spline.midpoints())
    from_start = spline._along(np.full(len(spline), 0.5))
    assert not np.array_equal(spline.reversed()._along(np.full(len(spline), 0.5))[::-1], from_start)
    # Made without trigonometry (numpy builds differ in its last bits; QGIS's Python is not the
    # package's), still the point halfway round.
    assert np.abs(spline.midpoints() - from_start).max() <= 1e-12


def test_neighbours_share_the_arcs_of_their_border_exactly():
    chosen = circlecut.scheme("lian4")
    splines = circlecut.arcs.limit_collection(chosen, TWO_SQUARES, [True, True], circlecut.Options(tolerance=1e-3))
    left, right = ({tuple(sorted([tuple(p[:2]), tuple(p[2:4])])) for p in s.pieces.tolist()} for s in splines)
    border = left & right
    assert border, "the border x = 1 is one spline, run both ways"
    for piece in border:
        assert piece[0][0] == piece[1][0] == 1.0, "the border is the straight line x = 1, its ends exact"
    samples = [s.sample() for s in splines]
    on_border = [{tuple(p) for p in s.tolist() if p[0] == 1.0} for s in samples]
    assert on_border[0] == on_border[1] and {(1.0, 0.0), (1.0, 1.0)} <= on_border[0]
    for spline, square in zip(splines, TWO_SQUARES):
        reference = circlecut.subdivide(square, "lian4", 12, keep_ends=False)
        assert spline.distance(reference).max() > 1e-3, "alone, the border would bulge: here it is kept"
        assert len(spline.corners) == 2, "the tangent may jump at the two nodes, nowhere else"
    alone = circlecut.arcs.limit_collection(
        chosen, TWO_SQUARES, [True, True], circlecut.Options(tolerance=1e-3, topology=False)
    )
    assert all(not s.corners for s in alone)
    assert np.allclose(alone[1].sample() - [1, 0], alone[0].sample(), atol=1e-12), "each square on its own"


def test_a_map_with_arcs_is_written_with_its_borders_shared(tmp_path):
    source = tmp_path / "map.geojson"
    polygons = [{"type": "Polygon", "coordinates": [s.tolist() + s[:1].tolist()]} for s in TWO_SQUARES]
    features = [{"type": "Feature", "properties": {}, "geometry": g} for g in polygons]
    source.write_text(json.dumps({"type": "FeatureCollection", "features": features}))
    coordinates = []
    for flag in ([], ["--no-topology"]):
        out = tmp_path / "out.wkt"
        result = _cli("smooth", source, "-o", out, "--arcs", "--tolerance", "0.001", *flag)
        assert result.returncode == 0, result.stderr
        lines = out.read_text().splitlines()
        assert len(lines) == 2 and all(line.startswith("CURVEPOLYGON(") for line in lines)
        tokens = [set(re.findall(r"-?[\d.]+(?:e-?\d+)? -?[\d.]+(?:e-?\d+)?", line)) for line in lines]
        coordinates.append(tokens[0] & tokens[1])
        if not flag:
            assert all("1 0, 1 1" in line or "1 1, 1 0" in line for line in lines), "the border, straight"
    assert coordinates[0] == {"1 0", "1 1"}, "both polygons pass through the nodes"
    # Each fitted alone, each square is its incircle: the two touch at (1, 0.5), and share nothing else.
    assert not coordinates[1] & {"1 0", "1 1"} and len(coordinates[1]) <= 1, coordinates[1]


def test_arcs_that_would_overflow_float64_are_refused_not_infinite():
    with pytest.raises(circlecut.InputError, match="overflow float64: scale it down"):
        circlecut.arcs.fit(np.array([[0, 0], [1e308, 1e308], [-1e308, 1e308]]), 0.1)


@pytest.mark.parametrize("tolerance", ["0.1", True, None, [0.1]])
def test_a_tolerance_that_is_not_a_number_is_refused_in_one_line(tolerance):
    with pytest.raises(circlecut.InputError, match="tolerance must be a finite number > 0, got"):
        circlecut.arcs.fit([[0, 0], [1, 0], [1, 1]], tolerance)
    with pytest.raises(circlecut.errors.BadValueError, match="tolerance = 0 is out of range"):
        circlecut.arcs.fit([[0, 0], [1, 0], [1, 1]], 0)


def _rounded_rectangle(width=40.0, height=20.0, r=5.0):
    """Corners at 18 points 5° apart, sides at points 0.5 apart: 4 quarter circles and 4 segments."""
    signs = [(1, 1), (-1, 1), (-1, -1), (1, -1)]
    centres = [np.array([sx * (width / 2 - r), sy * (height / 2 - r)]) for sx, sy in signs]
    points = []
    for k, centre in enumerate(centres):
        angles = k * np.pi / 2 + np.radians(np.arange(0, 90, 5))
        points += list(centre + r * np.c_[np.cos(angles), np.sin(angles)])
        finish = (k + 1) * np.pi / 2
        a = centre + r * np.array([np.cos(finish), np.sin(finish)])
        b = centres[(k + 1) % 4] + r * np.array([np.cos(finish), np.sin(finish)])
        steps = round(float(np.hypot(*(b - a))) / 0.5)
        points += [a + (b - a) * t for t in np.arange(steps) / steps]
    return np.array(points), centres


@pytest.mark.parametrize("tolerance", [1e-1, 1e-2, 1e-4, 1e-6])
def test_a_rounded_rectangle_is_fitted_by_its_own_four_arcs_and_four_segments(tolerance):
    points, centres = _rounded_rectangle()
    spline = circlecut.arcs.fit(points, tolerance, closed=True)
    assert len(spline) == 8 and spline.is_arc.tolist() == [True, False] * 4
    assert np.allclose(spline.centres[spline.is_arc], centres, atol=1e-9)
    assert np.allclose(spline.radii[spline.is_arc], 5.0, atol=1e-9)
    assert (spline.tangent_jumps() <= joint_allowance(spline)).all()


def test_glyphs_take_few_more_pieces_than_a_greedy_fitter_without_tangents():
    """Roboto's glyphs, corners of 30° kept, at 0.5 font units: the tangent-continuous spline against
    an independent greedy three-point fitter on the limit curve (tests/greedy_arcs.py), whose pieces
    may meet at any angle. Measured 1.54 times its count (`make bench`, (e)); the fit that took the
    farthest step each time made 2.2 times."""
    pytest.importorskip("fontTools")
    import greedy_arcs
    import realdata

    ours = theirs = 0
    for character in "@&gRS":
        for contour in realdata.glyph(character):
            ours += len(circlecut.subdivide(contour, "lian4", arcs=True, tolerance=0.5, keep_corners=30))
            fine = circlecut.subdivide(contour, "lian4", tolerance=0.05, keep_corners=30)
            theirs += greedy_arcs.pieces(fine, 0.5, closed=True)
    assert ours <= 1.7 * theirs, (ours, theirs)


# -- maps: valid where the input was, one geometry per feature -------------------------------------

SQUARE = np.array([[0.0, 0], [10, 0], [10, 10], [0, 10]])
#: A hole 0.2 inside the square: chaikin's limit curves of the two are about 0.2 apart, so arcs within
#: 0.5 of them may cross.
HOLE = ((SQUARE - 5) * 0.96 + 5)[::-1]


def _fitted_ring_pair(policy):
    report = circlecut.pipeline.Report()
    splines = circlecut.arcs.limit_collection(
        circlecut.scheme("chaikin"),
        [SQUARE, HOLE],
        [True, True],
        circlecut.Options(tolerance=0.5, on_invalid=policy),
        groups=[0, 0],
        report=report,
    )
    shapely = pytest.importorskip("shapely")
    outer, hole = (s.sample(tolerance=1e-4) for s in splines)
    return splines, shapely.is_valid(shapely.Polygon(outer, [hole])), report


def test_arcs_that_would_cross_are_fitted_less_until_they_do_not():
    _, valid, report = _fitted_ring_pair("keep")
    assert not valid and report.held_back == 0, "as fitted, the hole's arcs cross the shell's"
    splines, valid, report = _fitted_ring_pair("reduce")
    assert valid and report.held_back == 2 and report.jobs == 2, report
    # Held back a level or more, not all the way: still arcs, tangent-continuous.
    assert all(spline.is_arc.any() and not spline.corners for spline in splines)
    assert all((spline.tangent_jumps() <= joint_allowance(spline)).all() for spline in splines)
    with pytest.raises(
        circlecut.errors.CrossingError, match=r"curve \d: its arcs cross curve \d where the input did not"
    ):
        _fitted_ring_pair("raise")


def _feature_collection(*geometries):
    return {
        "type": "FeatureCollection",
        "features": [{"type": "Feature", "properties": {}, "geometry": g} for g in geometries],
    }


def _ring(points):
    points = np.asarray(points, dtype=float)
    return points.tolist() + points[:1].tolist()


MAP = _feature_collection(
    {"type": "Polygon", "coordinates": [_ring(SQUARE), _ring((SQUARE - 5) * 0.5 + 5)]},
    {"type": "MultiPolygon", "coordinates": [[_ring(SQUARE + [20, 0])], [_ring(SQUARE + [40, 0])]]},
    {"type": "LineString", "coordinates": [[0, 20], [10, 30], [20, 20]]},
    {"type": "MultiLineString", "coordinates": [[[0, 40], [10, 50], [20, 40]], [[0, 60], [10, 61]]]},
    {"type": "Point", "coordinates": [3, 4]},
    None,
)


@pytest.mark.parametrize(
    "args, kinds",
    [
        (["--levels", "2"], ["POLYGON((", "MULTIPOLYGON(((", "LINESTRING(", "MULTILINESTRING((", "POINT(3 4)"]),
        (
            ["--arcs", "--tolerance", "0.01"],
            [
                "CURVEPOLYGON(CIRCULARSTRING(",
                "MULTISURFACE(CURVEPOLYGON(",
                "COMPOUNDCURVE(",
                "MULTICURVE(",
                "POINT(3 4)",
            ],
        ),
    ],
)
def test_wkt_of_a_map_is_one_geometry_per_feature_with_its_holes(tmp_path, args, kinds):
    source, out = tmp_path / "map.geojson", tmp_path / "out.wkt"
    source.write_text(json.dumps(MAP))
    result = _cli("smooth", source, "-o", out, *args)
    assert result.returncode == 0, result.stderr
    lines = out.read_text().splitlines()
    assert len(lines) == 6 and lines[5] == "GEOMETRYCOLLECTION EMPTY", lines
    for line, kind in zip(lines, kinds):
        assert line.startswith(kind), (kind, line[:60])
    # The shell and its hole in one polygon: two rings, both circles (lian4 keeps the squares'
    # incircles), the hole's inside the shell's.
    if args[0] != "--arcs":
        assert lines[0].count("), (") == 1, "the shell and its hole"
    else:
        rings = re.findall(r"CIRCULARSTRING\(([^()]*)\)", lines[0])
        assert len(rings) == 2
        radii = [np.abs(np.array([[float(v) for v in p.split()] for p in r.split(",")]) - 5).max() for r in rings]
        assert radii[0] == pytest.approx(5, abs=1e-9) and radii[1] == pytest.approx(2.5, abs=1e-9)


def test_topojson_to_wkt_writes_features_whose_shared_arcs_are_the_same_numbers(tmp_path):
    """Two squares sharing the arc x = 1 (bent, so that it has arcs of its own), one feature each."""
    topology = {
        "type": "Topology",
        "arcs": [
            [[1, 0], [1.2, 0.5], [1, 1]],
            [[1, 1], [0, 1], [0, 0], [1, 0]],
            [[1, 0], [2, 0], [2, 1], [1, 1]],
        ],
        "objects": {
            "squares": {
                "type": "GeometryCollection",
                "geometries": [{"type": "Polygon", "arcs": [[0, 1]]}, {"type": "Polygon", "arcs": [[2, ~0]]}],
            }
        },
    }
    source, out = tmp_path / "map.topojson", tmp_path / "out.wkt"
    source.write_text(json.dumps(topology))
    result = _cli("smooth", source, "-o", out, "--arcs", "--tolerance", "0.001")
    assert result.returncode == 0, result.stderr
    lines = out.read_text().splitlines()
    assert len(lines) == 2 and all(line.startswith("CURVEPOLYGON(") for line in lines)

    shared = wkt_arcs(lines[0]) & wkt_arcs(lines[1])
    assert shared and all(float(mid.split()[0]) > 1 for _, mid in shared), "the bent border's arcs, alike"
    ends = {end for pair, _ in shared for end in pair}
    for end in ends:
        assert lines[0].count(end) == lines[1].count(end) == 2, "each arc's ends are its neighbours' too"
    assert all(("1 0" in line) and ("1 1" in line) for line in lines), "both pass through the nodes"
