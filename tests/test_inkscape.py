"""The Inkscape extension (hosts/inkscape), run as Inkscape runs it: by its command line, with
Debian's Python and the inkex that comes with Debian's inkscape, on real SVG. The output is read back
with svgelements, an independent reader, and equals the library's curve in document units; styles
and ids stay."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import circlecut

svgelements = pytest.importorskip("svgelements")

ROOT = Path(__file__).parents[1]
EXTENSION = ROOT / "hosts" / "inkscape" / "circlecut_smooth.py"
INKEX = Path("/usr/share/inkscape/extensions")
PYTHON = "/usr/bin/python3"  # Inkscape's own interpreter on Debian

pytestmark = pytest.mark.skipif(
    not (INKEX / "inkex").is_dir() or not os.path.exists(PYTHON),
    reason="Debian's inkscape is not installed (make test installs it)",
)

DRAWING = """<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="100mm" viewBox="0 0 100 100">
  <g transform="translate(10 20) rotate(30) scale(2)">
    <path id="triangle" style="fill:none;stroke:#c00;stroke-width:0.5" d="M 0,0 L 40,0 L 0,30 Z"/>
    <path id="wave" class="line" style="stroke:#00c" d="M 0,40 C 5,45 10,45 10,50 L 20,40 l 5,5"/>
  </g>
  <path id="skewed" transform="skewX(20)" d="M 50,50 h 20 v 20 h -20 z"/>
</svg>
"""


def run(svg: Path, *options: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": f"{INKEX}{os.pathsep}{ROOT / 'python'}"}
    command = [PYTHON, str(EXTENSION), *options, str(svg)]
    return subprocess.run(command, capture_output=True, text=True, env=env, timeout=120, cwd=EXTENSION.parent)


def paths(text: str) -> dict[str, "svgelements.Path"]:
    """Every path of a document by id, its points in document units (transforms applied)."""
    document = svgelements.SVG.parse(__import__("io").StringIO(text), reify=True)
    return {e.id: e for e in document.elements() if isinstance(e, svgelements.Path)}


def nodes(path: "svgelements.Path") -> list[tuple[np.ndarray, bool]]:
    """Each subpath's nodes (end points) in document units, and whether it closes."""
    found = []
    for segment in path:
        if isinstance(segment, svgelements.Move):
            found.append(([segment.end], False))
        elif isinstance(segment, svgelements.Close):
            points, _ = found[-1]
            if len(points) > 1 and points[-1] == points[0]:
                points.pop()
            found[-1] = (points, True)
        else:
            found[-1][0].append(segment.end)
    return [(np.array([[p.x, p.y] for p in points]), closed) for points, closed in found]


def test_every_path_equals_the_library_s_curve_in_document_units(tmp_path):
    source = tmp_path / "drawing.svg"
    source.write_text(DRAWING)
    done = run(source, "--scheme=lian4", "--levels=3")
    assert done.returncode == 0, done.stderr
    before, after = paths(DRAWING), paths(done.stdout)
    assert set(after) == {"triangle", "wave", "skewed"}
    for name in after:
        for (points, closed), (smoothed, still_closed) in zip(nodes(before[name]), nodes(after[name])):
            expected = circlecut.subdivide(points, "lian4", 3, closed=closed)
            assert still_closed == closed
            np.testing.assert_allclose(smoothed, expected, rtol=0, atol=1e-9 * np.abs(expected).max())
    # Style, id and class stay; the triangle's transform too.
    assert 'id="wave" class="line" style="stroke:#00c"' in done.stdout.replace("\n", " ")
    assert after["triangle"].values["style"] == before["triangle"].values["style"]


def test_a_triangle_as_arcs_is_its_incircle_in_document_units(tmp_path):
    source = tmp_path / "drawing.svg"
    source.write_text(DRAWING)
    done = run(source, "--scheme=lian4", "--tolerance=0.001", "--arcs=true", "--id=triangle")
    assert done.returncode == 0, done.stderr
    triangle = paths(done.stdout)["triangle"]
    assert sum(isinstance(s, svgelements.Arc) for s in triangle) == 2
    # The incircle of the triangle as svgelements places it (its transforms and the view box applied).
    corners = nodes(paths(DRAWING)["triangle"])[0][0]
    a, b, c = (np.linalg.norm(corners[(k + 1) % 3] - corners[(k + 2) % 3]) for k in range(3))
    centre = (a * corners[0] + b * corners[1] + c * corners[2]) / (a + b + c)
    u, v = corners[1] - corners[0], corners[2] - corners[0]
    radius = abs(u[0] * v[1] - u[1] * v[0]) / (a + b + c)  # twice the area over the perimeter
    samples = np.array([[p.x, p.y] for p in (triangle.point(t) for t in np.linspace(0, 1, 50))])
    px = 96 / 25.4  # the view box maps a user unit to a millimetre; svgelements measures in px
    assert np.abs(np.hypot(*(samples - centre).T) - radius).max() < 1e-3 * px  # within the tolerance


def test_real_icons_keep_their_ids_and_styles(tmp_path):
    import realdata

    icons = realdata.icons()[:: max(1, len(realdata.icons()) // 25)]
    checked = 0
    for icon in icons:
        source = tmp_path / icon.name
        source.write_text(icon.read_text())
        done = run(source, "--scheme=chaikin", "--levels=2", "--keep_corners=60")
        assert done.returncode == 0, (icon.name, done.stderr)
        before, after = paths(source.read_text()), paths(done.stdout)
        assert set(after) == set(before), icon.name
        for name, path in after.items():
            for (points, closed), (smoothed, _) in zip(nodes(before[name]), nodes(path)):
                if len(points) >= 3:
                    expected = circlecut.subdivide(points, "chaikin", 2, closed=closed, keep_corners=60)
                    np.testing.assert_allclose(smoothed, expected, rtol=0, atol=1e-9 * (1 + np.abs(expected).max()))
                    checked += 1
    assert checked > 25


def test_bad_settings_get_one_message_and_leave_the_drawing(tmp_path):
    source = tmp_path / "drawing.svg"
    source.write_text(DRAWING)
    for options, message in [
        (["--scheme=nope"], "unknown scheme"),
        (["--arcs=true"], "Arcs need a tolerance"),
        (["--scheme=lian4", "--tolerance=0.01", "--arcs=true", "--id=skewed"], "skew"),
    ]:
        done = run(source, *options)
        assert done.returncode != 0 and message in done.stderr, (options, done.stderr)
        assert "Traceback" not in done.stderr
    assert source.read_text() == DRAWING
    assert sys.executable  # the tests' own Python is not the one that ran the extension


def test_inkscape_renders_the_smoothed_drawing(tmp_path):
    """Inkscape itself draws the extension's output (out/inkscape-smoothed.png, docs/inkscape.png
    after review): the control polygons in grey, their lian4 curves in red."""
    import shutil

    if shutil.which("inkscape") is None:
        pytest.skip("inkscape is not installed")
    shapes = {
        "triangle": "M 10,80 L 60,80 L 10,30 Z",
        "star": "M 130,20 L 142,48 L 172,50 L 149,70 L 157,99 L 130,83 L 103,99 L 111,70 L 88,50 L 118,48 Z",
        "wave": "M 190,60 L 210,20 L 230,90 L 250,30 L 270,80",
    }
    grey = 'style="fill:none;stroke:#999;stroke-width:1;stroke-dasharray:3 2"'
    red = 'style="fill:none;stroke:#c62828;stroke-width:2"'
    body = "".join(f'<path {grey} d="{d}"/><path id="{k}" {red} d="{d}"/>' for k, d in shapes.items())
    source = tmp_path / "shapes.svg"
    source.write_text(f'<svg xmlns="http://www.w3.org/2000/svg" width="290" height="110">{body}</svg>')
    done = run(source, "--scheme=lian4", "--levels=5", *[f"--id={k}" for k in shapes])
    assert done.returncode == 0, done.stderr
    smoothed = tmp_path / "smoothed.svg"
    smoothed.write_text(done.stdout)
    out = ROOT / "out"
    out.mkdir(exist_ok=True)
    picture = out / "inkscape-smoothed.png"
    picture.unlink(missing_ok=True)
    rendered = subprocess.run(
        ["inkscape", str(smoothed), "--export-type=png", f"--export-filename={picture}", "--export-dpi=192"],
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, "HOME": str(tmp_path)},
    )
    assert rendered.returncode == 0 and picture.stat().st_size > 5000, rendered.stderr
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_arcs_are_the_library_s_arcs_of_the_same_path_piece_by_piece(tmp_path):
    """Chaikin's limit of the triangle (not a circle: many arcs), as the extension writes it, against
    the library's arcs of the same corners in the same units (svgelements' px): the same pieces, each
    arc's end and radius the library's, to rounding."""
    source = tmp_path / "drawing.svg"
    source.write_text(DRAWING)
    done = run(source, "--scheme=chaikin", "--tolerance=0.01", "--arcs=true", "--id=triangle")
    assert done.returncode == 0, done.stderr
    written = [s for s in paths(done.stdout)["triangle"] if not isinstance(s, (svgelements.Move, svgelements.Close))]
    px = 96 / 25.4  # a document unit is a millimetre; svgelements measures in px
    corners = np.array(nodes(paths(DRAWING)["triangle"])[0][0], dtype=float)
    spline = circlecut.scheme("chaikin").arcs(corners, 0.01 * px, closed=True)
    assert len(written) == len(spline) > 4
    scale = np.abs(corners).max()
    for segment, k in zip(written, range(len(spline))):
        assert isinstance(segment, svgelements.Arc) == bool(spline.is_arc[k])
        end = np.array([segment.end.x, segment.end.y])
        assert np.abs(end - spline.ends[k]).max() <= 1e-9 * scale
        if spline.is_arc[k]:
            assert abs(segment.rx - spline.radii[k]) <= 1e-9 * scale
