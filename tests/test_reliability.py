"""What the README's reliability section promises: whatever a caller sends, a typed error or finite
points; a refused allocation is a MemoryError and the process lives; a bounded number of threads;
and from the command line, one line and exit 2, no traceback, no file left, the old output untouched."""

import contextlib
import json
import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import circlecut
from circlecut.formats.files import TEMP_PREFIX, TEMP_SUFFIX
from support import SCHEMES, writing

SQUARE = [[0, 0], [1, 0], [1, 1], [0, 1]]
EXE = Path(sys.executable).with_name("circlecut")
#: An address-space limit far below what the outputs asked for below need (2 GiB and more).
MEMORY_LIMIT = 1_000_000_000


def _command(*args):
    return [str(EXE)] if EXE.exists() else [sys.executable, "-m", "circlecut.cli"]


def _limited():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def _python_under_limit(code: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, preexec_fn=_limited
    )


# -- finite or refused -------------------------------------------------------------------------


@pytest.mark.parametrize(
    "points,closed,params",
    [
        # Found by a random hunt: a turn whose tangent underflows to 0 with eps = 0 made 0 / 0.
        ([[0, 0], [1, 0], [2, 0], [3, 0], [5, 5e-324]], False, {"eps": 0}),
        ([[0, 0], [1e8, 0], [2e8, 0], [4e8, 4.94065646e-316]], True, {"eps": 0, "kappa": 1e-9}),
        ([[0, 0], [1e-310, 5e-324], [2e-310, 0], [1, 1e-320]], True, {"eps": 0}),
    ],
)
def test_lian4_needles_with_eps_zero_give_finite_points(points, closed, params):
    out = circlecut.subdivide(points, "lian4", 4, closed=closed, **params)
    assert np.isfinite(out).all()


def _extreme_params(name: str) -> list[dict]:
    """Every parameter at the ends of its range (just inside open ends) and at its default."""
    choices: list[dict] = [{}]
    for param in circlecut.scheme(name).info()["params"]:
        low, high = param["range"]["low"], param["range"]["high"]
        ends = [low if not param["range"]["low_open"] else (low + 1e-12 if low == 0 else low * (1 + 1e-12))]
        ends.append(1e300 if high is None or high == float("inf") else high * (1 - 1e-12))
        if not param["range"]["low_open"] and low == 0:
            ends.append(0.0)
        choices += [{param["name"]: e} for e in ends]
    return choices


SCALES = [5e-324, 1e-310, 1e-300, 1e-8, 1.0, 1e8, 1e300]


@st.composite
def degenerate_polygons(draw):
    """Polygons that stress the arithmetic: near-collinear, needles, repeats, at every scale."""
    n = draw(st.integers(2, 7))
    scale = draw(st.sampled_from(SCALES))
    kind = draw(st.sampled_from(["random", "grid", "flat", "needle"]))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    if kind == "random":
        points = rng.normal(size=(n, 2))
    elif kind == "grid":
        points = np.round(rng.normal(size=(n, 2)) * 3)
    elif kind == "flat":
        points = rng.normal(size=(n, 2)) * [1.0, 1e-12]
    else:
        points = np.column_stack([np.arange(n, dtype=float), np.zeros(n)])
        points[rng.integers(n), 1] = draw(st.sampled_from([5e-324, 1e-300, 1e-16]))
    return points * scale


@settings(max_examples=3 * int(os.environ.get("CIRCLECUT_FUZZ_EXAMPLES", "100")), deadline=None)
@given(degenerate_polygons(), st.sampled_from(SCHEMES), st.integers(1, 4), st.booleans(), st.integers(0, 99))
def test_every_scheme_gives_finite_points_or_a_typed_error(points, name, levels, closed, pick):
    choices = _extreme_params(name)
    params = choices[pick % len(choices)]
    try:
        out = circlecut.subdivide(points, name, levels, closed=closed and len(points) >= 3, **params)
    except circlecut.InputError:
        return
    assert np.isfinite(out).all(), (name, params)


# -- sizes, counts and memory ------------------------------------------------------------------


def test_an_output_no_address_space_holds_is_a_memory_error():
    with pytest.raises(MemoryError, match="cannot allocate memory for 3458764513820540928 points"):
        circlecut.subdivide([[0, 0], [1, 0], [0, 1]], "chaikin", 60, max_points=2**64 - 1)
    assert isinstance(circlecut.errors.AllocationError("x"), MemoryError)


def test_counts_beyond_the_core_word_are_typed_errors_or_no_limit():
    with pytest.raises(circlecut.errors.TooManyLevelsError, match="levels = 18446744073709551616 is too many"):
        circlecut.subdivide(SQUARE, "chaikin", 2**64)
    with pytest.raises(circlecut.errors.TooManyLevelsError, match="levels = 100000000000000000000 is too many"):
        circlecut.scheme("chaikin").level_sizes(4, 10**20)
    # A budget above what the core counts means no limit.
    assert len(circlecut.subdivide(SQUARE, "chaikin", 2, max_points=2**80)) == 16


def test_a_tolerance_finer_than_float64_shows_is_refused_at_once():
    finest = circlecut.THRESHOLDS["FINEST_TOLERANCE"]
    big = np.array(SQUARE) * 1e6
    with pytest.raises(circlecut.errors.BadValueError, match=r"tolerance 1e-08 is finer than float64 can show"):
        circlecut.subdivide(big, "lian4", tolerance=1e-8)
    assert len(circlecut.subdivide(np.array(SQUARE), "chaikin", tolerance=finest * 10)) > 4


def test_max_segment_on_a_curve_without_edges_is_refused_by_count():
    with pytest.raises(circlecut.errors.TooFewPointsError, match="open polygon needs at least 2 points, got 1"):
        circlecut.subdivide([[0, 0]], "chaikin", max_segment=0.1, closed=False)


@pytest.mark.parametrize(
    "settings_",
    [
        {"levels": np.int64(2)},
        {"levels": np.uint8(2)},
        {"tolerance": np.float32(0.01)},
        {"tolerance": np.float64(0.01)},
        {"max_segment": np.float16(0.5)},
        {"levels": 2, "max_points": np.int32(1000)},
        {"levels": 2, "threads": np.int64(2)},
    ],
)
def test_numpy_scalars_are_numbers(settings_):
    out = circlecut.subdivide(SQUARE, "chaikin", **settings_)
    assert np.isfinite(out).all() and len(out) > 4


@pytest.mark.parametrize("offset", [-(2**31), 2**31 - 1, 2**40, 33, -33])
def test_linear_offsets_out_of_range_are_refused_not_wrapped(offset):
    with pytest.raises(circlecut.errors.BadRuleError, match=rf"offset {offset} is beyond ±32"):
        circlecut.LinearScheme(2, [[(offset, 1.0)], [(0, 1.0)]])


@pytest.mark.parametrize(
    "code",
    [
        "circlecut.subdivide(SQUARE, 'chaikin', 25, max_points=10**9)",
        "circlecut.subdivide_many([SQUARE, SQUARE], scheme='lian4', levels=24, max_points=10**9)",
    ],
)
def test_under_a_memory_limit_a_big_output_is_a_memory_error_and_the_process_lives(code):
    result = _python_under_limit(
        f"import circlecut\nSQUARE = {SQUARE}\ntry:\n    {code}\nexcept MemoryError as e:\n"
        "    print('MemoryError:', e)\nprint(len(circlecut.subdivide(SQUARE, 'chaikin', 3)))\n"
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("MemoryError: ") and result.stdout.splitlines()[-1] == "32", result.stdout


def test_under_a_memory_limit_the_command_says_out_of_memory_and_writes_nothing(tmp_path):
    source, target = tmp_path / "in.json", tmp_path / "out.json"
    source.write_text(json.dumps(SQUARE))
    target.write_text("precious")
    result = subprocess.run(
        _command() + ["smooth", str(source), "-o", str(target), "--levels", "25", "--max-points", "1000000000"],
        capture_output=True,
        text=True,
        timeout=120,
        preexec_fn=_limited,
    )
    assert result.returncode == 2 and result.stderr.count("\n") == 1, result.stderr
    assert "out of memory" in result.stderr and "Traceback" not in result.stderr
    assert target.read_text() == "precious" and sorted(os.listdir(tmp_path)) == ["in.json", "out.json"]


# -- threads -----------------------------------------------------------------------------------


def _os_threads() -> int:
    return len(os.listdir("/proc/self/task"))


@pytest.mark.skipif(not os.path.isdir("/proc/self/task"), reason="counts threads through /proc")
def test_many_thread_counts_leave_a_bounded_number_of_threads():
    curve = np.random.default_rng(0).normal(size=(200_000, 2))
    circlecut.subdivide(curve, "chaikin", 1)  # the default pool, if any
    before = _os_threads()
    for threads in [*range(1, 40), 1000, 10**6, 2**63]:
        circlecut.subdivide(curve, "chaikin", 1, threads=threads)
        circlecut.subdivide(SQUARE, "chaikin", 1, threads=threads)
    cores = os.cpu_count() or 1
    # Each pool has at most `cores` threads, and a request above the cores is clamped to one of them.
    assert _os_threads() - before <= cores * cores, (before, _os_threads())
    np.testing.assert_array_equal(
        circlecut.subdivide(curve, "lian4", 2, threads=1), circlecut.subdivide(curve, "lian4", 2, threads=10**6)
    )


FORKED = """
import concurrent.futures, multiprocessing, sys
import numpy as np
import circlecut

curve = np.random.default_rng(0).normal(size=(200_000, 2))

def smoothed(_):
    return circlecut.subdivide(curve, "chaikin", 2).sum()  # large enough to run on the pool

if __name__ == "__main__":
    here = smoothed(0)  # the parent's pools start here; forked children inherit them, threadless
    fork = multiprocessing.get_context("fork")
    with fork.Pool(2) as pool:
        assert pool.map(smoothed, range(4)) == [here] * 4
    with concurrent.futures.ProcessPoolExecutor(2, mp_context=fork) as executor:
        assert list(executor.map(smoothed, range(4))) == [here] * 4
    print("ok")
"""


@pytest.mark.skipif(sys.platform != "linux", reason="fork is the default start method on Linux")
def test_children_forked_after_the_pool_has_run_smooth_as_the_parent_does(tmp_path):
    script = tmp_path / "forked.py"
    script.write_text(FORKED)
    run = subprocess.Popen(
        [sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True
    )
    try:
        out, err = run.communicate(timeout=120)  # a few seconds when it works; forever when it hangs
    except subprocess.TimeoutExpired:
        os.killpg(run.pid, signal.SIGKILL)  # the script and the children it forked
        run.communicate()
        pytest.fail("a child forked after the pool had run hung")
    assert run.returncode == 0 and out.strip() == "ok", err[-2000:]


# -- the command line against hostile input ----------------------------------------------------

TRIANGLE = "[[0,0],[4,0],[0,3]]"
DEEP_SVG = (
    '<svg xmlns="http://www.w3.org/2000/svg">'
    + "<g>" * 5000
    + '<polygon points="0,0 4,0 0,3"/>'
    + "</g>" * 5000
    + "</svg>"
)
#: Entities that expand to 10⁹ copies ("billion laughs"): expat refuses the amplification.
LAUGHS = (
    '<!DOCTYPE s [<!ENTITY l0 "lol">'
    + "".join(f'<!ENTITY l{i} "{f"&l{i - 1};" * 10}">' for i in range(1, 10))
    + "]><svg>&l9;</svg>"
)
HOSTILE = [
    ("deep.json", "[" * 100_000 + "]" * 100_000, [], "JSON: nested too deeply to read"),
    ("digits.json", "[[0,0],[1,0],[" + "9" * 5000 + ",1]]", [], "JSON: a whole number has more than"),
    ("nan.json", "[[0,0],[1,0],[NaN,1]]", [], "error: JSON: NaN is not a number circlecut accepts"),
    ("huge.json", "[[0,0],[1,0],[1e999,1]]", [], "point 2 has a non-finite coordinate"),
    ("type.geojson", '{"type": {}, "coordinates": []}', [], 'must be an object with a "type" string'),
    ("deep.geojson", '{"type":"GeometryCollection","geometries":' * 3000 + "[]" + "}" * 3000, [], "nested"),
    ("ring.geojson", '{"type":"Polygon","coordinates":[[[0,0],[1,0]]]}', [], "ring"),
    ("matrix.svg", '<svg><polygon transform="matrix(1,2)" points="0,0 4,0 0,3"/></svg>', [], "matrix(1,2) takes 6"),
    ("epoints.svg", '<svg><polygon points="e,e 4,0 0,3"/></svg>', [], "points must be numbers, got 'e'"),
    ("odd.svg", '<svg><polygon points="0,0 4,0 0"/></svg>', [], "polygon 0"),
    ("path.svg", '<svg><path d="M0 0 L 4 0 L 0 3 Q"/></svg>', [], "path command Q needs a number"),
    ("notxml.svg", "<svg><polygon", [], "SVG"),
    ("laughs.svg", LAUGHS, [], "amplification"),
    ("bad.csv", "x,y\n0,0\n4,0\na,3\n", [], "CSV line 4"),
    ("bad.topojson", '{"type":"Topology","objects":{"a":{"type":"Polygon","arcs":[[5]]}},"arcs":[]}', [], "arc"),
    ("arcs.topojson", '{"type":"Topology","objects":{},"arcs":[[[0,"x"]]]}', [], "TopoJSON"),
    # A name with an escape sequence (it would clear the screen) is spelled out, not sent to the terminal.
    (
        "esc.topojson",
        '{"type":"Topology","objects":{"\\u001b[2J":{"type":"Polygon","arcs":[[5]]}},"arcs":[]}',
        [],
        "\\x1b[2J: Polygon",
    ),
    ("t1.json", TRIANGLE, ["--levels", "1e21"], "invalid int value: '1e21'"),
    ("t2.json", TRIANGLE, ["--levels", "99999999999999999999999"], "is too many: at most 64"),
    ("t3.json", TRIANGLE, ["--levels", "40"], "over the budget of 50000000 points"),
    ("t4.json", TRIANGLE, ["--tolerance", "nan"], "tolerance must be a finite number > 0"),
    ("t5.json", TRIANGLE, ["--tolerance", "1e-300"], "tolerance 1e-300 is finer than float64 can show"),
    ("t6.json", TRIANGLE, ["--kappa", "inf"], "kappa = inf is out of range"),
    ("t7.json", TRIANGLE, ["--eps", "-1"], "eps = -1 is out of range"),
    ("t8.json", TRIANGLE, ["--max-points", "-5"], "--max-points must be a whole number >= 0"),
    ("t9.json", TRIANGLE, ["--keep-corners", "400"], "--keep-corners must be an angle"),
    ("t10.json", TRIANGLE, ["--scheme", "lian4", "--w", "0.5"], 'lian4 has no parameter "w"'),
    ("t11.json", TRIANGLE, ["--from", "xml"], "xml"),
    (
        "snap.geojson",
        '{"type":"MultiLineString","coordinates":[[[1e300,0],[2e300,1e300]],[[2e300,1e300],[0,3e300]]]}',
        ["--snap", "1e-300"],
        "snap 1e-300 is too fine for coordinates as large as 2e+300",
    ),
    # One budget for the whole document, not per curve or per internal chunk.
    (
        "many.json",
        json.dumps([{"points": [[0, 0], [1, 0], [0, 1]]}] * 20_000),
        ["--levels", "3", "--max-points", "100000"],
        "the output would have 480000 points after 3 levels, over the budget of 100000 points",
    ),
    ("deep.svg", DEEP_SVG, [], "nested too deeply to write back as SVG"),
]


@pytest.mark.parametrize("name,text,args,message", HOSTILE, ids=[h[0] for h in HOSTILE])
def test_hostile_input_exits_2_with_one_line_and_leaves_the_old_output(tmp_path, name, text, args, message):
    source, target = tmp_path / name, tmp_path / ("old.svg" if name.endswith(".svg") else "old.json")
    source.write_text(text)
    target.write_text("precious")
    result = subprocess.run(
        _command() + ["smooth", str(source), "-o", str(target), *args], capture_output=True, text=True, timeout=60
    )
    assert result.returncode == 2, (result.returncode, result.stderr)
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr, result.stderr
    assert result.stderr[:-1].isprintable(), repr(result.stderr)
    assert message in result.stderr, result.stderr
    assert target.read_text() == "precious" and sorted(os.listdir(tmp_path)) == sorted([name, target.name])


@pytest.mark.parametrize(
    "args, redirect, message",
    [
        (["info", "IN", "--levels", "9" * 20], {}, "is too many: at most 64"),
        (["smooth", "IN"], {"stdout": subprocess.DEVNULL, "close": 1}, "cannot write to standard output: it is closed"),
        (["smooth", "-", "-o", "OUT"], {"close": 0}, "cannot read standard input: it is closed"),
    ],
)
def test_closed_streams_and_huge_counts_are_one_line_not_an_internal_error(tmp_path, args, redirect, message):
    source = tmp_path / "in.json"
    source.write_text(TRIANGLE)
    argv = [str(source) if a == "IN" else str(tmp_path / "out.json") if a == "OUT" else a for a in args]
    closing = redirect.get("close")
    # The stream closed in the child before circlecut starts, as `>&-` or `<&-` does in a shell.
    result = subprocess.run(
        _command() + argv,
        stderr=subprocess.PIPE,
        text=True,
        timeout=60,
        preexec_fn=(lambda: os.close(closing)) if closing is not None else None,
    )
    assert result.returncode == 2, result.stderr
    assert result.stderr.count("\n") == 1 and message in result.stderr, result.stderr


def _target_kinds(tmp_path):
    folder = tmp_path / "folder"
    folder.mkdir()
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    return {"a folder": folder, "a FIFO": fifo, "a device": Path("/dev/null")}


@pytest.mark.parametrize("kind", ["a folder", "a FIFO", "a device"])
def test_output_that_is_not_a_regular_file_is_refused(tmp_path, kind):
    target = _target_kinds(tmp_path)[kind]
    result = subprocess.run(
        _command() + ["smooth", "-", "-o", str(target), "--to", "json"],
        input=TRIANGLE,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert result.returncode == 2 and "only replaces regular files" in result.stderr, result.stderr
    assert not [n for n in os.listdir(tmp_path) if n.startswith(TEMP_PREFIX)]


def test_output_through_a_symlink_replaces_its_target(tmp_path):
    real, link = tmp_path / "real.json", tmp_path / "link.json"
    real.write_text("old")
    link.symlink_to(real.name)
    result = subprocess.run(
        _command() + ["smooth", "-", "-o", str(link)], input=TRIANGLE, capture_output=True, text=True, timeout=60
    )
    assert result.returncode == 0, result.stderr
    assert link.is_symlink() and len(json.loads(real.read_text())) == 6


def _start_a_long_write(tmp_path):
    """A command busy writing a large output (a million points of JSON), once its temporary file exists."""
    source, target = tmp_path / "in.json", tmp_path / "out.json"
    source.write_text(json.dumps([[np.cos(a), np.sin(a)] for a in np.linspace(0, 6, 1000)]))
    target.write_text("precious")
    command = _command() + ["smooth", str(source), "-o", str(target), "--levels", "12", "--max-points", "10000000"]
    return writing(command, tmp_path), target


@pytest.mark.slow
@pytest.mark.parametrize(
    "signum,status",
    [(signal.SIGINT, 130), (signal.SIGTERM, 128 + signal.SIGTERM), (signal.SIGHUP, 128 + signal.SIGHUP)],
)
def test_a_stopped_write_leaves_no_temporary_file_and_the_old_output(tmp_path, signum, status):
    process, target = _start_a_long_write(tmp_path)
    process.send_signal(signum)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == status, stderr
    assert "Traceback" not in stderr and stderr.count("\n") <= 1, stderr
    assert target.read_text() == "precious" and sorted(os.listdir(tmp_path)) == ["in.json", "out.json"]


@pytest.mark.slow
def test_a_killed_writer_s_temporary_file_is_removed_by_the_next_run(tmp_path):
    process, target = _start_a_long_write(tmp_path)
    process.kill()  # SIGKILL: nothing can clean up
    process.communicate(timeout=60)
    left = [n for n in os.listdir(tmp_path) if n.startswith(TEMP_PREFIX) and n.endswith(TEMP_SUFFIX)]
    assert left and target.read_text() == "precious"
    result = subprocess.run(
        _command() + ["smooth", "-", "-o", str(target)], input=TRIANGLE, capture_output=True, text=True, timeout=60
    )
    assert result.returncode == 0, result.stderr
    assert sorted(os.listdir(tmp_path)) == ["in.json", "out.json"]


@pytest.mark.slow
def test_ctrl_c_while_a_large_input_is_parsed_ends_the_command_at_once(tmp_path):
    """The parse of a large JSON file is one native call that does not return to Python before it
    is done (seconds for 25 MB, half a minute for 300 MB); Ctrl-C answers within a second all the
    same, and leaves nothing behind."""
    import pty

    curve = '{"points":[[0.1,0.2],[1.5,0.25],[0.75,1.125]],"name":"a triangle"}'
    source, target = tmp_path / "in.json", tmp_path / "out.json"
    source.write_text("[" + ",".join([curve] * 400_000) + "]")  # 27 MB
    main, terminal = pty.openpty()  # a terminal, so that the progress line shows the parse begin
    command = _command() + ["smooth", str(source), "-o", str(target)]
    # As from a terminal: SIGINT not ignored. A background job, or a test runner's worker, starts its
    # children with SIGINT ignored, and circlecut leaves an ignored SIGINT ignored.
    process = subprocess.Popen(
        command,
        stderr=terminal,
        stdout=subprocess.DEVNULL,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    os.close(terminal)
    seen = b""
    deadline = time.monotonic() + 60
    while b"parsing" not in seen and time.monotonic() < deadline:
        seen += os.read(main, 4096)
    assert b"reading 27 MB: parsing it" in seen, seen
    time.sleep(0.3)  # into the parse itself, which takes seconds
    sent = time.monotonic()
    process.send_signal(signal.SIGINT)
    process.wait(timeout=60)
    answered = time.monotonic() - sent
    with contextlib.suppress(OSError):
        seen += os.read(main, 4096)
    os.close(main)
    assert process.returncode == 130 and b"circlecut: interrupted" in seen, seen
    assert answered < 1.0, f"Ctrl-C answered after {answered:.2f} s"
    assert sorted(os.listdir(tmp_path)) == ["in.json"]


def test_the_validity_check_is_not_quadratic_on_a_hatch():
    """Long zigzag rows sharing one x-range, none crossing: a sweep along x would compare every pair
    (10^10 for these 100,000 segments' worth of rows at 2 levels: hours); the check must end within
    its bound, and finds nothing to hold back."""
    script = """
import numpy as np, circlecut
x = np.linspace(0.0, 100.0, 20)
rows = [np.column_stack([x, r + 0.3 * (np.arange(20) % 2)]).tolist() for r in range(50_000)]
out = circlecut.smooth({"type": "MultiLineString", "coordinates": rows}, "lian4", 2, on_invalid="reduce")
print(len(out["coordinates"]), sum(len(r) for r in out["coordinates"]))
"""
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    rows, points = map(int, done.stdout.split())
    assert rows == 50_000 and points == 50_000 * circlecut.scheme("lian4").level_sizes(20, 2, closed=False)[-1]
