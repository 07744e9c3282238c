"""The circlecut command: formats, stdin/stdout, atomic output, exit status 2 with one line on stderr."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import circlecut
from support import SCHEMES

EXE = Path(sys.executable).with_name("circlecut")
TRIANGLE = [[0, 0], [4, 0], [1, 3]]


def run(*args, stdin=""):
    command = [str(EXE)] if EXE.exists() else [sys.executable, "-m", "circlecut.cli"]
    return subprocess.run(command + [str(a) for a in args], input=stdin, capture_output=True, text=True, timeout=60)


def test_schemes_prints_the_registry_as_a_table_that_fits_the_terminal():
    result = subprocess.run([str(EXE), "schemes"], capture_output=True, text=True, env={**os.environ, "COLUMNS": "100"})
    assert result.returncode == 0
    lines = result.stdout.splitlines()
    assert lines[0].split()[:3] == ["name", "arity", "kind"]
    rows = [line for line in lines[1:] if not line.startswith(" ")]
    assert [line.split()[0] for line in rows] == SCHEMES
    assert "kappa=1, eps=1e-12" in next(line for line in lines if line.startswith("lian4"))
    assert max(len(line) for line in lines) <= 100
    # Every caveat is there, wrapped beneath its scheme.
    text = " ".join(line.strip() for line in lines)
    for info in circlecut.registry():
        for caveat in info["caveats"]:
            assert " ".join(caveat.split()) in text


def test_schemes_json_is_the_registry():
    result = run("schemes", "--json")
    assert result.returncode == 0
    assert json.loads(result.stdout) == json.loads(json.dumps(circlecut.registry()))


def test_smooth_a_bare_list_from_stdin_to_stdout():
    # A bare list of points in, a bare list out (closed by default).
    result = run("smooth", "-", "--scheme", "lian4", "--levels", "3", stdin=json.dumps(TRIANGLE))
    assert result.returncode == 0, result.stderr
    out = json.loads(result.stdout)
    np.testing.assert_array_equal(out, circlecut.subdivide(TRIANGLE, "lian4", 3))


def test_numbers_round_trip_exactly(tmp_path):
    source = tmp_path / "in.json"
    source.write_text(json.dumps({"points": TRIANGLE, "closed": False, "name": "kept"}))
    result = run("smooth", source, "-o", tmp_path / "out.json", "--scheme", "quintic", "--levels", "2")
    assert result.returncode == 0 and result.stdout == ""
    out = json.loads((tmp_path / "out.json").read_text())
    assert out["closed"] is False and out["name"] == "kept"
    expected = circlecut.subdivide(TRIANGLE, "quintic", 2, closed=False)
    assert np.array_equal(np.array(out["points"]), expected)  # bit for bit through the text


def test_many_curves_keep_their_shape_and_topology(tmp_path):
    curves = [
        {"points": TRIANGLE, "closed": True},
        {"points": [[0, 0], [1, 1], [2, 0]], "closed": False},
        {"points": [[0, 0], [3, 0], [3, 3], [0, 3]]},
    ]
    source = tmp_path / "many.json"
    source.write_text(json.dumps(curves))
    result = run("smooth", source, "--open", "--scheme", "chaikin", "--levels", "1")
    out = json.loads(result.stdout)
    assert [c["closed"] for c in out] == [True, False, False]  # --open only where "closed" is absent
    assert [len(c["points"]) for c in out] == [6, 6, 8]


def test_csv_in_and_out(tmp_path):
    source = tmp_path / "in.csv"
    source.write_text("x,y\n0,0\n4,0\n1,3\n\n0,0\n2,0\n2,2\n0,2\n")
    result = run("smooth", source, "-o", tmp_path / "out.csv", "--scheme", "lian4", "--levels", "2")
    assert result.returncode == 0, result.stderr
    blocks = (tmp_path / "out.csv").read_text().strip().split("\n\n")
    assert [len(b.splitlines()) for b in blocks] == [12, 16]
    first = np.array([[float(v) for v in line.split(",")] for line in blocks[0].splitlines()])
    np.testing.assert_array_equal(first, circlecut.subdivide(TRIANGLE, "lian4", 2))
    as_json = run("smooth", source, "--to", "json", "--levels", "1")
    assert [len(c["points"]) for c in json.loads(as_json.stdout)] == [6, 8]


def test_parameters_reach_the_scheme():
    plain = json.loads(run("smooth", "-", "--levels", "2", stdin=json.dumps(TRIANGLE)).stdout)
    tight = json.loads(run("smooth", "-", "--levels", "2", "--kappa", "0.5", stdin=json.dumps(TRIANGLE)).stdout)
    np.testing.assert_array_equal(tight, circlecut.subdivide(TRIANGLE, "lian4", 2, kappa=0.5))
    assert tight != plain
    ends = json.loads(
        run("smooth", "-", "--open", "--no-keep-ends", "--scheme", "chaikin", stdin=json.dumps(TRIANGLE)).stdout
    )
    assert ends[0] == [1.0, 0.0]


@pytest.mark.parametrize(
    "args,message",
    [
        (["--max-segment", "-1"], "--max-segment must be a finite number > 0"),
        (["--keep-corners", "400"], "--keep-corners must be an angle"),
        (["--max-points", "3"], "over the budget of 3 points; --max-points sets the budget"),
        (["--tolerance", "1e-3", "--max-points", "20"], "--max-points sets the budget"),
    ],
)
def test_messages_name_the_command_line_flags_not_python_arguments(args, message):
    result = run("smooth", "-", *args, stdin=json.dumps(TRIANGLE))
    assert result.returncode == 2 and message in result.stderr, result.stderr
    assert not any(name in result.stderr for name in ("max_segment", "keep_corners", "max_points"))


@pytest.mark.parametrize(
    "stdin,args,message",
    [
        ("[[0,0],[1,0],[NaN,1]]", [], "NaN is not a number circlecut accepts"),
        ("[[0,0],[1,0],[1e999,1]]", [], "point 2 has a non-finite coordinate"),
        ("[[0,0],[1,0]]", [], "closed polygon needs at least 3 points, got 2"),
        ('[[0,0],[1,"a"],[2,2]]', [], "point 1 must be [x, y] with two numbers"),
        ('{"points": [[0,0],[1,0],[1,1]], "closed": "yes"}', [], '"closed" must be true or false'),
        ("[[0,0],[1,0],[1,1]", [], "JSON: Expecting"),
        ('[{"points": [[0,0],[1,0],[1,1]]}, {"points": [[0,0]]}]', [], "curve 1: a closed polygon needs"),
        ("[[0,0],[1,0],[1,1]]", ["--levels", "-1"], "levels must be a whole number >= 0, got -1"),
        ("[[0,0],[1,0],[1,1]]", ["--kappa", "0"], "kappa = 0 is out of range"),
        ("[[0,0],[1,0],[1,1]]", ["--w", "1.5", "--scheme", "lian3"], "w = 1.5 is out of range"),
        ("[[0,0],[1,0],[1,1]]", ["--scheme", "nope"], 'unknown scheme "nope"'),
        ("[[0,0],[1,0],[1,1]]", ["--levels", "30"], "over the budget of 50000000 points"),
        ("[[0,0],[1,0],[1,1]]", ["--levels", "x"], "invalid int value: 'x'"),
        ("[[0,0],[1,0],[1,1]]", ["--bogus"], "unrecognized arguments: --bogus"),
    ],
)
def test_bad_input_exits_2_with_one_line_and_leaves_no_file(tmp_path, stdin, args, message):
    target = tmp_path / "out.json"
    result = run("smooth", "-", "-o", target, *args, stdin=stdin)
    assert result.returncode == 2
    assert len(result.stderr.splitlines()) == 1 and message in result.stderr, result.stderr
    assert not target.exists() and os.listdir(tmp_path) == []


def test_an_error_never_touches_an_existing_output(tmp_path):
    target = tmp_path / "out.json"
    target.write_text("precious")
    result = run("smooth", "-", "-o", target, "--levels", "-1", stdin=json.dumps(TRIANGLE))
    assert result.returncode == 2 and target.read_text() == "precious"
    assert os.listdir(tmp_path) == ["out.json"]


def test_unreadable_input_and_unwritable_output_are_input_errors(tmp_path):
    missing = run("smooth", tmp_path / "missing.json")
    assert missing.returncode == 2 and "cannot read" in missing.stderr
    nowhere = run("smooth", "-", "-o", tmp_path / "no" / "such" / "dir.json", stdin=json.dumps(TRIANGLE))
    assert nowhere.returncode == 2 and "cannot write" in nowhere.stderr
    odd = run("smooth", tmp_path / "in.txt")
    assert odd.returncode == 2 and "cannot tell the format" in odd.stderr


@pytest.mark.slow
def test_demo_writes_drawings_the_gallery_and_the_findings_and_links_them(tmp_path):
    import re

    (tmp_path / "editor").mkdir()
    (tmp_path / "editor" / "index.html").write_text("<!doctype html>")
    result = run("demo", tmp_path / "demo", "--editor", "../editor/index.html")
    assert result.returncode == 0, result.stderr
    written = sorted(p.name for p in (tmp_path / "demo").iterdir())
    assert {"index.html", "square.svg", "findings.md", "gallery"} <= set(written) and len(written) >= 12
    svg = (tmp_path / "demo" / "scalene_triangle.svg").read_text()
    assert svg.startswith("<svg") and svg.rstrip().endswith("</svg>") and 'stroke-dasharray="4 3"' in svg
    # The README's headline schemes are drawn beside lian4.
    assert "incircle_spline, 5 levels" in svg and "circle_spline, 5 levels" in svg
    # Every page links to the others, and every link leads to a file that is there.
    for page in (tmp_path / "demo" / "index.html", tmp_path / "demo" / "gallery" / "index.html"):
        links = re.findall(r'<a href="([^"]+)"', page.read_text())
        assert len(links) >= 2, page
        for link in links:
            assert (page.parent / link).resolve().is_file(), (page, link)


def test_the_progress_bar_moves_within_one_long_curve():
    """A lone curve tells the bar after each level, so the bar moves during it."""
    from circlecut import pipeline

    seen = []
    t = np.linspace(0, 2 * np.pi, 5000, endpoint=False)
    ring = np.column_stack([np.cos(t), np.sin(t)])
    pipeline.smooth_arrays(
        circlecut.scheme("lian4"),
        [ring],
        np.array([True]),
        circlecut.Options(levels=4),
        progress=lambda done, total: seen.append(done),
    )
    assert seen[:4] == [0.25, 0.5, 0.75, 1.0]


DESIGN = {
    "points": TRIANGLE,
    "closed": True,
    "name": "tri",
    "design": {"scheme": "dlg4", "params": {"w": 0.04}, "levels": 3},
}


def test_a_design_file_is_smoothed_with_the_settings_it_carries():
    result = run("smooth", "-", stdin=json.dumps(DESIGN))
    assert result.returncode == 0, result.stderr
    out = json.loads(result.stdout)
    np.testing.assert_array_equal(out["points"], circlecut.subdivide(TRIANGLE, "dlg4", 3, True, w=0.04))
    # The output is the curve: its other members stay, the design does not (it would be smoothed again).
    assert out["name"] == "tri" and "design" not in out


@pytest.mark.parametrize(
    ("options", "expected"),
    [
        (["--levels", "1"], ("dlg4", 1, {"w": 0.04})),
        (["--w", "0.02"], ("dlg4", 3, {"w": 0.02})),
        (["--scheme", "chaikin"], ("chaikin", 3, {})),  # another scheme: the design's parameters go
        (["--scheme", "dlg4"], ("dlg4", 3, {"w": 0.04})),
    ],
)
def test_the_command_line_overrides_a_design(options, expected):
    result = run("smooth", "-", *options, stdin=json.dumps(DESIGN))
    assert result.returncode == 0, result.stderr
    name, levels, params = expected
    np.testing.assert_array_equal(
        json.loads(result.stdout)["points"], circlecut.subdivide(TRIANGLE, name, levels, True, **params)
    )


def test_a_tolerance_replaces_the_designs_levels():
    result = run("smooth", "-", "--tolerance", "1e-3", stdin=json.dumps(DESIGN))
    assert result.returncode == 0, result.stderr
    expected = circlecut.subdivide(TRIANGLE, "dlg4", tolerance=1e-3, w=0.04)
    np.testing.assert_array_equal(json.loads(result.stdout)["points"], expected)


@pytest.mark.parametrize(
    ("design", "message"),
    [
        (3, '"design" must be an object'),
        ({"scheme": 7}, '"scheme" must be a scheme name'),
        ({"scheme": "lian4", "params": {"kappa": "big"}}, '"params" must map parameter names to numbers'),
        ({"scheme": "lian4", "levels": 2.5}, '"levels" must be a whole number'),
        ({"scheme": "nope"}, 'unknown scheme "nope"'),
        ({"scheme": "lian4", "params": {"kappa": -1}}, "kappa = -1"),
    ],
)
def test_a_bad_design_exits_2_with_one_line(design, message):
    result = run("smooth", "-", stdin=json.dumps({"points": TRIANGLE, "design": design}))
    assert result.returncode == 2
    assert message in result.stderr and len(result.stderr.strip().splitlines()) == 1


def test_curves_with_different_designs_are_refused():
    curves = [DESIGN, {**DESIGN, "design": {"scheme": "lian4", "levels": 2}}]
    result = run("smooth", "-", stdin=json.dumps(curves))
    assert result.returncode == 2
    assert "carry different designs" in result.stderr


def test_a_library_warning_is_one_line_without_its_source(monkeypatch, capsys):
    import warnings

    from circlecut import cli

    def warns(args):
        warnings.warn_explicit("a reader's note\non two lines", RuntimeWarning, "/site-packages/lib.py", 7)

    monkeypatch.setattr(cli, "_run", warns)
    assert cli.main(["schemes"]) == 0
    err = capsys.readouterr().err
    assert err == "circlecut: warning: a reader's note on two lines\n"
    assert warnings.showwarning is not cli._warning_line  # put back after the command
