"""circlecut's speed beside the speed of light and its peers, measured in one run on this machine.

    make bench                  # full workloads, writes bench/results.md
    python bench/run.py --smoke # tiny inputs: checks the harness (part of make test)

Every figure is the median of several repetitions; ratios compare figures of the same run. The
circlecut contenders of (a) take their repetitions in turn, so that the machine's drift falls on all.
Workloads: (a) one closed ring of 1M vertices, 1 and 5 levels; (b) 100k closed polygons of 8
vertices, 3 levels; (c) 10k open polylines of 100 vertices, 4 levels; (d) a whole map, Natural Earth's
countries at 1:50m (world-atlas, fetched from npm into out/data; 1:110m with --smoke) as GeoJSON, with
and without shared borders, and by tolerance; (e) arc splines against the polyline of the same
tolerance and against an independent greedy fitter, on bootstrap-icons, Roboto glyphs and the 1:110m
countries.
"""

from __future__ import annotations

import argparse
import ctypes
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import circlecut

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests"))
import realdata  # noqa: E402  (the tests' fetcher of public data)


def ring(n):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 1 + 0.1 * np.sin(7 * t)
    return np.column_stack([r * np.cos(t), r * np.sin(t)])


def polygons(m, k, rng):
    t = np.linspace(0, 2 * np.pi, k, endpoint=False)
    base = np.column_stack([np.cos(t), np.sin(t)])
    return (base[None] * rng.uniform(0.5, 2, (m, 1, 1)) + rng.uniform(-100, 100, (m, 1, 2))).reshape(-1, 2)


def polylines(m, k, rng):
    steps = rng.normal(0, 1, (m, k, 2)).cumsum(axis=1) + rng.uniform(-100, 100, (m, 1, 2))
    return steps.reshape(-1, 2)


def median_times(fns, repeats):
    """``median_time`` of several contenders, their repetitions taken in turn (one of each, then the next
    round), so that a drift of the machine (its memory, its clock) during the run falls on all of them:
    the median time and the output's point count of each."""
    times: dict = {name: [] for name in fns}
    points = {}
    for _ in range(repeats):
        for name, fn in fns.items():
            start = time.perf_counter()
            points[name] = len(fn())  # the result is dropped at once: no contender pays for another's memory
            times[name].append(time.perf_counter() - start)
    return {name: (statistics.median(t), points[name]) for name, t in times.items()}


def median_time(fn, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def numpy_chaikin(points, levels, closed=True, count=1):
    """Vectorised Chaikin with np.roll over `count` equal closed curves (or open ones, ends kept)."""
    p = points.reshape(count, -1, 2)
    for _ in range(levels):
        q = np.roll(p, -1, axis=1) if closed else p[:, 1:]
        a = p if closed else p[:, :-1]
        cut = np.stack([0.75 * a + 0.25 * q, 0.25 * a + 0.75 * q], axis=2).reshape(count, -1, 2)
        p = cut if closed else np.concatenate([p[:, :1], cut, p[:, -1:]], axis=1)
    return p.reshape(-1, 2)


def sol_library(workdir):
    """bench/sol.c compiled for this machine, or None without a C compiler."""
    library = os.path.join(workdir, "libsol.so")
    command = ["cc", "-O3", "-march=native", "-shared", "-fPIC", os.path.join(HERE, "sol.c"), "-o", library]
    if subprocess.run(command, capture_output=True).returncode != 0:
        return None
    lib = ctypes.CDLL(library)
    lib.sol_chaikin.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p, ctypes.c_int]
    lib.sol_chaikin_levels.argtypes = (
        [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_int] + [ctypes.c_void_p] * 3 + [ctypes.c_int]
    )
    return lib


def peak_memory(call: str, setup: str) -> float:
    """Peak resident memory a call adds, in bytes, measured in a fresh interpreter: the high-water mark
    is reset after the setup (Linux: /proc/self/clear_refs), so the input's own temporaries do not hide it."""
    code = f"""
import numpy as np, circlecut, sys
sys.path.insert(0, {HERE!r})
from run import *
{setup}
def status(key):
    return next(int(line.split()[1]) for line in open('/proc/self/status') if line.startswith(key)) * 1024
open('/proc/self/clear_refs', 'w').write('5')
before = status('VmRSS:')
out = {call}
print(status('VmHWM:') - before)
"""
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    try:
        return float(result.stdout.strip())
    except ValueError:
        return float("nan")


def split(coords, k):
    return coords.reshape(-1, k, 2)


def peers(row, a, workdir, rng, repeats):
    """The other libraries' Chaikin on the same workloads, where they are installed (make bench
    installs them): shapelysmooth one geometry at a time, as its users call it; turf in Node."""
    workloads = [
        ("(a) 1 level", [a], 1, True),
        ("(a) 5 levels", [a], 5, True),
        ("(b) 100k × 8, 3 levels", split(polygons(100_000, 8, rng), 8), 3, True),
        ("(c) 10k × 100 open, 4 levels", split(polylines(10_000, 100, rng), 100), 4, False),
    ]
    try:
        import shapely
        from shapelysmooth import chaikin_smooth
    except ImportError:
        chaikin_smooth = None
    if chaikin_smooth is not None:
        for label, curves, levels, closed in workloads:
            geoms = [shapely.Polygon(c) if closed else shapely.LineString(c) for c in curves]
            t, out = median_time(lambda: [chaikin_smooth(g, iters=levels) for g in geoms], min(repeats, 3))
            count = sum(len(g.exterior.coords) - 1 if closed else len(g.coords) for g in out)
            row(label, "shapelysmooth chaikin_smooth", t, count)
    turf = os.path.join(HERE, "turf.mjs")
    if shutil.which("node") and os.path.isdir(os.path.join(HERE, "node_modules", "@turf")):
        for label, curves, levels, closed in workloads:
            if not closed:
                continue  # polygonSmooth smooths polygons only
            data = os.path.join(workdir, "rings.json")
            with open(data, "w") as handle:
                json.dump([c.tolist() for c in curves], handle)
            result = subprocess.run(
                ["node", "--max-old-space-size=16000", turf, data, str(levels), "3"], capture_output=True, text=True
            )
            if result.returncode == 0:
                measured = json.loads(result.stdout)
                row(label, "turf polygonSmooth (Node)", measured["seconds"], measured["points"])
    postgis(row, workloads, workdir)


PG_BIN = "/usr/lib/postgresql/15/bin"
PG_PORT = "54329"


def postgis_available() -> bool:
    control = "/usr/share/postgresql/15/extension/postgis.control"
    if os.path.exists(os.path.join(PG_BIN, "initdb")) and os.path.exists(control):
        return True
    if os.geteuid() != 0:
        return False
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    subprocess.run(["apt-get", "update", "-qq"], capture_output=True, env=env)
    subprocess.run(["apt-get", "install", "-y", "-qq", "postgresql-15-postgis-3"], capture_output=True, env=env)
    return os.path.exists(control)


def postgis(row, workloads, workdir):
    """PostGIS ST_ChaikinSmoothing in a throwaway cluster on a local socket (Debian's packages,
    installed when missing and running as root), timed by the server itself (EXPLAIN ANALYZE), so
    that no result travels to the client."""
    if not postgis_available() or shutil.which("runuser") is None:
        return
    os.chmod(workdir, 0o777)
    data, log = os.path.join(workdir, "pgdata"), os.path.join(workdir, "pg.log")
    as_postgres = ["runuser", "-u", "postgres", "--"]
    subprocess.run(
        as_postgres + [f"{PG_BIN}/initdb", "-D", data, "-A", "trust", "-U", "postgres"], capture_output=True, check=True
    )
    options = f"-k {workdir} -p {PG_PORT} -c listen_addresses=''"
    subprocess.run(
        as_postgres + [f"{PG_BIN}/pg_ctl", "-D", data, "-o", options, "-l", log, "-w", "start"],
        capture_output=True,
        check=True,
    )
    try:

        def sql(statement):
            command = as_postgres + [
                f"{PG_BIN}/psql",
                "-h",
                workdir,
                "-p",
                PG_PORT,
                "-d",
                "postgres",
                "-v",
                "ON_ERROR_STOP=1",
                "-qAt",
                "-c",
                statement,
            ]
            done = subprocess.run(command, capture_output=True, text=True)
            if done.returncode != 0:
                raise RuntimeError(f"PostGIS: {done.stderr.strip()}")
            return done.stdout.strip()

        sql("CREATE EXTENSION postgis")
        # circlecut's own extension (make postgres), in the same server, beside ST_ChaikinSmoothing.
        extension = os.path.exists("/usr/share/postgresql/15/extension/circlecut.control")
        if extension:
            sql("CREATE EXTENSION circlecut")
        for label, curves, levels, closed in workloads:
            path = os.path.join(workdir, "geometries.wkt")
            with open(path, "w") as handle:
                for c in curves:
                    ring = np.vstack([c, c[:1]]) if closed else c
                    body = ",".join(f"{x!r} {y!r}" for x, y in ring.tolist())
                    handle.write(f"POLYGON(({body}))\n" if closed else f"LINESTRING({body})\n")
            os.chmod(path, 0o644)
            sql(
                "DROP TABLE IF EXISTS g; CREATE TABLE g (wkt text); "
                f"COPY g FROM '{path}'; ALTER TABLE g ADD COLUMN geom geometry; "
                "UPDATE g SET geom = ST_GeomFromText(wkt)"
            )
            sql("VACUUM ANALYZE g")  # not inside the transaction of a multi-statement -c
            calls = [("PostGIS ST_ChaikinSmoothing", f"ST_ChaikinSmoothing(geom, {levels})")]
            if extension:
                calls += [
                    (f"circlecut_smooth {name}, in PostgreSQL", f"circlecut_smooth(geom, '{name}', {levels})")
                    for name in ("chaikin", "lian4")
                ]
            for contender, call in calls:
                query = f"SELECT sum(ST_NPoints({call})) FROM g"
                times = []
                for _ in range(3):
                    plan = json.loads(sql(f"EXPLAIN (ANALYZE, TIMING OFF, FORMAT JSON) {query}"))
                    times.append(plan[0]["Execution Time"] / 1e3)
                points = int(sql(query)) - (len(curves) if closed else 0)  # a ring repeats its first vertex
                row(label, contender, statistics.median(times), points)
    finally:
        subprocess.run(as_postgres + [f"{PG_BIN}/pg_ctl", "-D", data, "-m", "fast", "-w", "stop"], capture_output=True)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--smoke", action="store_true", help="tiny inputs, no results file (tests the harness)")
    parser.add_argument("--output", default=os.path.join(HERE, "results.md"))
    args = parser.parse_args(argv)
    scale = 1000 if args.smoke else 1
    repeats = 2 if args.smoke else 5
    rng = np.random.default_rng(1)
    rows = []

    def row(workload, contender, seconds, points, note=""):
        rows.append(
            {
                "workload": workload,
                "contender": contender,
                "seconds": seconds,
                "points": points,
                "rate": points / seconds,
                "note": note,
            }
        )

    with tempfile.TemporaryDirectory() as workdir:
        # Speed of light: one Chaikin level over a 1M-vertex ring, into a preallocated (touched) buffer
        # and into a fresh one, as an API that returns new memory must.
        n = 1_000_000 // scale
        a = ring(n)
        lib = sol_library(workdir)
        if lib is not None:
            for streaming in (0, 1):
                kind = "streaming" if streaming else "normal"
                out = np.empty((2 * n, 2))
                out[:] = 0
                t, _ = median_time(lambda: lib.sol_chaikin(a.ctypes.data, n, out.ctypes.data, streaming), repeats)
                row("(a) 1 level", f"speed of light, {kind} stores, preallocated", t, 2 * n)

                def fresh():
                    o = np.empty((2 * n, 2))
                    lib.sol_chaikin(a.ctypes.data, n, o.ctypes.data, streaming)
                    return o

                t, _ = median_time(fresh, repeats)
                row("(a) 1 level", f"speed of light, {kind} stores, new numpy array per call", t, 2 * n)
            # Five levels one after the other between two buffers written before, the last into the output.
            levels = 5
            size = n << levels
            buffers = [np.zeros((size // 2, 2)) for _ in range(2)]
            for streaming in (0, 1):
                kind = "streaming" if streaming else "normal"

                def five(o, streaming=streaming):
                    lib.sol_chaikin_levels(
                        a.ctypes.data,
                        n,
                        levels,
                        o.ctypes.data,
                        buffers[0].ctypes.data,
                        buffers[1].ctypes.data,
                        streaming,
                    )
                    return o

                out = np.zeros((size, 2))
                t, _ = median_time(lambda: five(out), repeats)
                row("(a) 5 levels", f"speed of light, {kind} stores, preallocated", t, size)
                t, _ = median_time(lambda: len(five(np.empty((size, 2)))), repeats)
                row("(a) 5 levels", f"speed of light, {kind} stores, new numpy array per call", t, size)
            del buffers, out  # 1 GiB that the contenders below must not find taken
        for levels in (1, 5):
            label = f"(a) {levels} level{'s' if levels > 1 else ''}"
            contenders = {
                f"circlecut {name}, {threads} thread{'s' if threads > 1 else ''}": (
                    lambda name=name, threads=threads: circlecut.subdivide(a, name, levels, threads=threads)
                )
                for name in ("chaikin", "lian4", "circle_spline", "incircle_spline")
                for threads in (1, 2)
            }
            for contender, (t, points) in median_times(contenders, repeats).items():
                row(label, contender, t, points)
            t, out = median_time(lambda: numpy_chaikin(a, levels), repeats)
            row(label, "numpy chaikin (np.roll)", t, len(out))
        # (b) many small polygons, (c) many open polylines, through the batch API.
        for label, coords, k, levels, closed in (
            ("(b) 100k × 8, 3 levels", polygons(100_000 // scale, 8, rng), 8, 3, True),
            ("(c) 10k × 100 open, 4 levels", polylines(max(10_000 // scale, 2), 100, rng), 100, 4, False),
        ):
            offsets = np.arange(0, len(coords) + 1, k)
            for name in ("chaikin", "lian4"):
                for threads in (1, 2):
                    t, (out, _) = median_time(
                        lambda: circlecut.subdivide_many(coords, offsets, name, levels, closed=closed, threads=threads),
                        repeats,
                    )
                    row(label, f"circlecut {name}, batch, {threads} thread{'s' if threads > 1 else ''}", t, len(out))
            t, out = median_time(lambda: numpy_chaikin(coords, levels, closed, len(offsets) - 1), repeats)
            row(label, "numpy chaikin (np.roll, batched)", t, len(out))
            if closed:
                # The same points as one ring: what the batch costs beyond the work itself.
                t, out = median_time(lambda: circlecut.subdivide(coords, "lian4", levels, threads=1), repeats)
                row(label, "circlecut lian4, the same points as one ring, 1 thread", t, len(out))

        if not args.smoke:
            peers(row, a, workdir, rng, repeats)

    maps = map_rows("110m" if args.smoke else "50m", 1 if args.smoke else 3)
    memory = {}
    if not args.smoke:
        n = 1_000_000
        for name in ("chaikin", "lian4"):
            for levels in (1, 5):
                used = peak_memory(f"circlecut.subdivide(a, {name!r}, {levels}, threads=1)", f"a = ring({n})")
                out_bytes = circlecut.scheme(name).level_sizes(n, levels)[-1] * 16
                memory[(name, levels)] = (used, (n * 16 + out_bytes))
    scaling = []
    if not args.smoke:
        for name in ("chaikin", "lian4"):
            for size in (10**3, 10**4, 10**5, 10**6, 10**7, 10**8):
                levels = 4
                t, out = median_time(
                    lambda: circlecut.subdivide(ring(size // 16), name, levels, max_points=2 * 10**8, threads=1),
                    3 if size < 10**8 else 1,
                )
                scaling.append((name, len(out), t))

    arcs = arc_rows(args.smoke)
    cluster = dask_rows(args.smoke, workdir)
    hatch = hatch_rows(args.smoke, repeats)
    with tempfile.TemporaryDirectory() as workdir:
        covered = coverage_rows(args.smoke, workdir, 1 if args.smoke else 3)
    text = report(rows, memory, scaling, maps, arcs, cluster, hatch, covered)
    print(text)
    if not args.smoke:
        tmp = args.output + ".tmp"
        with open(tmp, "w", encoding="utf-8") as handle:
            handle.write(text)
        os.replace(tmp, args.output)
    return 0


#: (f)'s driver: a LocalCluster of worker processes, then one timed run (read, smooth, write) per
#: line of stdin, each printing its time and the driver's and the largest worker's peak memory.
CLUSTER_DRIVER = """
import logging, shutil, sys, time, json
import dask_geopandas, distributed
from circlecut.integrations import dask as cluster_smoothing

def peak():
    return next(int(l.split()[1]) for l in open('/proc/self/status') if l.startswith('VmHWM:')) * 1024

def reset():
    open('/proc/self/clear_refs', 'w').write('5')

if __name__ == '__main__':
    source, target, workers = sys.argv[1], sys.argv[2], int(sys.argv[3])
    with distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                  dashboard_address=':0', silence_logs=logging.CRITICAL) as cluster, \
            distributed.Client(cluster) as client:
        for line in sys.stdin:
            topology = line.strip() == 'on'
            shutil.rmtree(target, ignore_errors=True)
            reset(); client.run(reset)
            start = time.perf_counter()
            ddf = dask_geopandas.read_parquet(source)
            cluster_smoothing.smooth(ddf, 'lian4', 2, topology=topology).to_parquet(target)
            took = time.perf_counter() - start
            print(json.dumps([took, peak(), max(client.run(peak).values())]), flush=True)
"""


def dask_rows(smoke, workdir):
    """(f): a made coverage (a jittered grid, borders shared exactly, rows in grid order so that every
    partition cut runs along shared borders) as a GeoParquet of 16 partitions, read, smoothed by lian4
    at 2 levels and written: by one process (geopandas and the shapely integration) and on a
    LocalCluster of 2 worker processes (one thread each), topology on and off, at about 1M and 10M
    input vertices. Times are medians (3 runs at 1M, 1 at 10M); peaks are the resident high-water
    marks: of the one process (the memory the work adds), of the driver and of the largest worker.
    Whether the cluster's output equals the one process's, bit for bit, is checked on each."""
    try:
        import dask_geopandas
        import geopandas
        import shapely

        from circlecut.integrations import shapely as geo
    except ImportError:
        return None
    sizes = [(12, 2)] if smoke else [(204, 3), (640, 1)]
    parts = 4 if smoke else 16
    out = []
    for side, repeats in sizes:
        frame = geopandas.GeoDataFrame(
            {"id": np.arange(side * side)}, geometry=coverage_polygons(side), crs="EPSG:3857"
        )
        vertices = int(shapely.get_num_coordinates(np.asarray(frame.geometry.array)).sum()) - len(frame)
        source = os.path.join(workdir, "coverage.parquet")
        shutil.rmtree(source, ignore_errors=True)
        dask_geopandas.from_geopandas(frame, npartitions=parts).to_parquet(source)
        del frame
        target = os.path.join(workdir, "single.parquet")
        parts_target = os.path.join(workdir, "parts.parquet")

        def here(target=target, source=source):
            geo.smooth(geopandas.read_parquet(source), "lian4", 2).to_parquet(target)

        t_single, _ = median_time(here, repeats)
        peak_single = peak_memory(
            f"geo.smooth(geopandas.read_parquet({source!r}), 'lian4', 2).to_parquet({target!r})",
            "import geopandas\nfrom circlecut.integrations import shapely as geo",
        )
        single = geopandas.read_parquet(target).geometry.array
        rows = [("one process", "", t_single, None, peak_single, True)]
        script = os.path.join(workdir, "driver.py")
        with open(script, "w", encoding="utf-8") as handle:
            handle.write(CLUSTER_DRIVER)
        for topology in ("on", "off"):
            runs = subprocess.run(
                [sys.executable, script, source, parts_target, "2"],
                input=f"{topology}\n" * repeats,
                capture_output=True,
                text=True,
            )
            measured = [json.loads(line) for line in runs.stdout.splitlines() if line.startswith("[")]
            if not measured:
                print(runs.stderr[-2000:], file=sys.stderr)
                continue
            there = geopandas.read_parquet(parts_target).geometry.array
            same = len(there) == len(single) and bool(shapely.equals_identical(there, single).all())
            t = statistics.median(m[0] for m in measured)
            rows.append(
                ("2 workers", topology == "on", t, max(m[1] for m in measured), max(m[2] for m in measured), same)
            )
        out.append({"polygons": side * side, "vertices": vertices, "partitions": parts, "rows": rows})
        shutil.rmtree(parts_target, ignore_errors=True)
    return out


def arc_rows(smoke):
    """(e): arc splines against the polyline of the same tolerance (lian4, by tolerance), and against
    an independent greedy fitter without the tangent condition (tests/greedy_arcs.py, on the limit
    curve within a tenth of the tolerance): primitives of each (segments of the simplified polyline;
    pieces of the arc spline; the greedy fitter's pieces), and the time of the first two."""
    import greedy_arcs
    from circlecut import formats

    rows = []
    icons = realdata.icons()[: 20 if smoke else 400]
    drawings = [c for path in icons for c in formats.read_file(str(path)).curves]
    document = realdata.countries("110m")
    rings = [np.asarray(r[:-1], dtype=float) for f in document["features"] for r in _rings(f["geometry"])]
    rings = rings[:20] if smoke else rings
    characters = "@&g" if smoke else "@&gRSa8%"
    glyphs = [contour for character in characters for contour in realdata.glyph(character)]
    sets = [
        (f"bootstrap-icons, {len(icons)} icons (16 units)", [(c.array(), c.closed) for c in drawings], 0.01, None),
        (
            f"Roboto glyphs {characters} (font units, 2048 to the em), corners of 30° kept",
            [(g, True) for g in glyphs],
            0.5,
            30,
        ),
        (f"world-atlas 110m, {len(rings)} rings (degrees)", [(r, True) for r in rings], 0.01, None),
    ]
    if not smoke:
        sets.append((f"world-atlas 110m, {len(rings)} rings (degrees)", [(r, True) for r in rings], 0.001, None))
    for label, curves, tolerance, corners in sets:
        curves = [(p, closed) for p, closed in curves if len(p) >= 3]
        options = {"tolerance": tolerance, "keep_corners": corners}
        segments = pieces = greedy = 0
        start = time.perf_counter()
        for p, closed in curves:
            segments += len(circlecut.subdivide(p, "lian4", closed=closed, **options)) - (0 if closed else 1)
        polyline_time = time.perf_counter() - start
        start = time.perf_counter()
        for p, closed in curves:
            pieces += len(circlecut.subdivide(p, "lian4", closed=closed, arcs=True, **options))
        arc_time = time.perf_counter() - start
        for p, closed in curves:
            fine = circlecut.subdivide(p, "lian4", closed=closed, tolerance=tolerance / 10, keep_corners=corners)
            greedy += greedy_arcs.pieces(fine, tolerance, closed)
        rows.append((label, tolerance, segments, pieces, greedy, polyline_time, arc_time))
    return rows


def coverage_polygons(n, k=6):
    """A jittered grid of n×n cells, each side cut into k pieces: a valid coverage whose neighbours
    share every border point exactly (each point is made from integer lattice coordinates)."""
    import shapely

    def jitter(u, v):
        h = np.sin(u * 12.9898 + v * 78.233) * 43758.5453
        return (h - np.floor(h) - 0.5) * 0.3

    # One cell's lattice points (each side from its corner, k steps), then every cell's, row by row.
    corners = np.array([(0, 0), (k, 0), (k, k), (0, k)])
    steps = np.sign(np.roll(corners, -1, axis=0) - corners)
    pattern = (corners[:, None, :] + steps[:, None, :] * np.arange(k)[None, :, None]).reshape(-1, 2)
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    origins = k * np.column_stack([i.ravel(), j.ravel()])
    u = (origins[:, None, :] + pattern[None, :, :]).astype(float)
    moved = (u + np.stack([jitter(u[..., 0], u[..., 1]), jitter(u[..., 1], u[..., 0])], axis=-1)) / k
    return list(shapely.polygons(moved))


def coverage_rows(smoke, workdir, repeats):
    """(h): GeoParquet coverages read, smoothed (lian4, 2 levels) and written by the CLI in this
    process, against geopandas reading the input and writing the output (the smoothed file, read
    back): a made one (a jittered grid, borders shared exactly) and world-atlas's countries at 1:10m
    (1:110m with --smoke)."""
    import geopandas as gpd

    from circlecut import cli

    side = 10 if smoke else 160
    made = gpd.GeoDataFrame({"id": np.arange(side * side)}, geometry=coverage_polygons(side), crs="EPSG:3857")
    world = gpd.GeoDataFrame.from_features(realdata.countries("110m" if smoke else "10m")["features"], crs="EPSG:4326")
    out = []
    for label, frame in (
        (f"a made coverage of {side * side:,} polygons", made),
        (f"world-atlas countries {'110m' if smoke else '10m'}, {len(world)} rows", world),
    ):
        source, target = os.path.join(workdir, "coverage.parquet"), os.path.join(workdir, "smoothed.parquet")
        copy = os.path.join(workdir, "copy.parquet")
        frame.to_parquet(source)
        vertices = int(frame.geometry.count_coordinates().sum())
        rows = []
        for run, extra in (
            ("circlecut, topology on (the default)", []),
            ("circlecut, topology on, --on-invalid keep", ["--on-invalid", "keep"]),
            ("circlecut, topology off", ["--no-topology"]),
        ):
            argv = ["smooth", source, "-o", target, "--levels", "2", "--quiet", *extra]
            rows.append((run, median_time(lambda argv=argv: cli.main(argv), repeats)[0]))
        cli.main(["smooth", source, "-o", target, "--levels", "2", "--quiet"])
        smoothed = gpd.read_parquet(target)
        output = int(smoothed.geometry.count_coordinates().sum())
        read = median_time(lambda: gpd.read_parquet(source), repeats)[0]
        write = median_time(lambda: smoothed.to_parquet(copy), repeats)[0]
        same = median_time(lambda: gpd.read_parquet(source).to_parquet(copy), repeats)[0]
        out.append(
            {
                "label": label,
                "vertices": vertices,
                "output": output,
                "read": read,
                "write": write,
                "same": same,
                "rows": rows,
            }
        )
    return out


def hatch_rows(smoke, repeats):
    """(g): the validity check where a sweep along x is quadratic: one MultiLineString of long zigzag
    rows, all sharing one x-range and none crossing, smoothed (lian4, 2 levels) with the check
    (``on_invalid="reduce"``) and without it (``"keep"``)."""
    count = 500 if smoke else 50_000
    x = np.linspace(0.0, 100.0, 20)
    lines = [np.column_stack([x, r + 0.3 * (np.arange(20) % 2)]).tolist() for r in range(count)]
    document = {"type": "MultiLineString", "coordinates": lines}
    times = {
        policy: median_time(lambda policy=policy: circlecut.smooth(document, "lian4", 2, on_invalid=policy), repeats)[0]
        for policy in ("keep", "reduce")
    }
    return {"rows": count, "vertices": 20 * count, **times}


def map_rows(resolution, repeats):
    """(d): the countries document smoothed whole, as a GIS user would: time, output points and peak
    memory (in a fresh interpreter), shared borders on and off, 3 levels and by tolerance."""
    import shapely

    document = realdata.countries(resolution)
    size = len(json.dumps(document))
    vertices = sum(len(r) for f in document["features"] for r in _rings(f["geometry"]))
    setup = (
        f"import sys, json; sys.path.insert(0, {os.path.join(HERE, '..', 'tests')!r}); import realdata; "
        f"doc = realdata.countries({resolution!r})"
    )
    out = []
    for label, settings in (
        ("lian4, 3 levels, topology on", "levels=3"),
        ("lian4, 3 levels, topology off", "levels=3, topology=False"),
        ("chaikin, 3 levels, topology on", "levels=3"),
        ("lian4, tolerance 0.001°, topology on", "tolerance=0.001"),
        ("lian4, tolerance 0.001°, topology off", "tolerance=0.001, topology=False"),
    ):
        scheme = label.split(",")[0]
        call = f"circlecut.smooth(doc, {scheme!r}, {settings})"
        t, result = median_time(lambda: eval(call, {"circlecut": circlecut, "doc": document}), repeats)
        geoms = shapely.from_geojson([json.dumps(f["geometry"]) for f in result["features"] if f["geometry"]])
        points = int(shapely.get_num_coordinates(geoms).sum())
        text = len(json.dumps(result, separators=(",", ":")))
        used = peak_memory(call, setup)
        out.append((label, t, points, text, used))
    return {
        "resolution": resolution,
        "bytes": size,
        "vertices": vertices,
        "rows": out,
        "crossings": native_crossings(lambda: circlecut.smooth(document, "lian4", tolerance=0.001)),
    }


def native_crossings(call) -> int:
    """How many times ``call`` crosses into the native module for its work: requests and crossing checks."""
    from circlecut import pipeline

    count = [0]
    native = pipeline._native
    collection, crossings = native.smooth_collection, native.crossings
    smooth, subdivide = circlecut.Scheme._smooth, circlecut.Scheme._run

    def counted(function):
        def wrapper(*args, **kwargs):
            count[0] += 1
            return function(*args, **kwargs)

        return wrapper

    circlecut.Scheme._smooth, circlecut.Scheme._run = counted(smooth), counted(subdivide)
    native.smooth_collection, native.crossings = counted(collection), counted(crossings)
    try:
        call()
    finally:
        circlecut.Scheme._smooth, circlecut.Scheme._run = smooth, subdivide
        native.smooth_collection, native.crossings = collection, crossings
    return count[0]


def _rings(geometry):
    if geometry is None:
        return []
    if geometry["type"] == "Polygon":
        return geometry["coordinates"]
    return [r for polygon in geometry["coordinates"] for r in polygon]


def _sol(rows, workload):
    """The fastest speed-of-light rate measured for this workload (else for one level)."""
    rates = [r["rate"] for r in rows if r["workload"] == workload and r["contender"].startswith("speed of light")]
    if not rates and workload != "(a) 1 level":
        return _sol(rows, "(a) 1 level")
    return max(rates, default=float("nan"))


def _targets(rows, memory) -> list[str]:
    """The measured figures beside their targets: one line each, met or missed."""
    seconds = {(r["workload"], r["contender"]): r["seconds"] for r in rows}
    lines = []

    def line(text, value, target, better):
        if value == value:  # not NaN: both sides were measured
            met = value >= target if better == "higher" else value <= target
            lines.append(
                f"- {text}: {value:.2f}× (target {'≥' if better == 'higher' else '≤'} {target:g}): "
                f"{'met' if met else 'missed'}."
            )

    five = "(a) 5 levels"
    chaikin = seconds.get((five, "circlecut chaikin, 1 thread"), float("nan"))
    sols = [t for (w, c), t in seconds.items() if w == five and c.startswith("speed of light")]
    fresh = [t for (w, c), t in seconds.items() if w == five and c.startswith("speed of light") and "new numpy" in c]
    if sols:
        line(
            "chaikin, 1M ring, 5 levels, against the fastest 5-level speed of light", min(sols) / chaikin, 0.7, "higher"
        )
        line(
            "the same, against the fastest that returns a new array as circlecut does",
            min(fresh) / chaikin,
            0.7,
            "higher",
        )
    postgis = "PostGIS ST_ChaikinSmoothing"
    batch = "(b) 100k × 8, 3 levels"
    for workload, what, contender, target in (
        (five, "lian4, 1M ring, 5 levels", "circlecut lian4, 1 thread", 8),
        (batch, "lian4, 100k × 8 polygons, 3 levels", "circlecut lian4, batch, 1 thread", 3),
    ):
        if (workload, postgis) in seconds and (workload, contender) in seconds:
            line(
                f"{what}, against PostGIS",
                seconds[workload, postgis] / seconds[workload, contender],
                target,
                "higher",
            )
    for workload, what in ((five, "1M ring, 5 levels"), (batch, "100k × 8 polygons, 3 levels")):
        inside = (workload, "circlecut_smooth chaikin, in PostgreSQL")
        if (workload, postgis) in seconds and inside in seconds:
            line(
                f"circlecut_smooth chaikin in SQL, {what}, against ST_ChaikinSmoothing",
                seconds[workload, postgis] / seconds[inside],
                1,
                "higher",
            )
    one, two = (seconds.get((batch, f"circlecut lian4, batch, {n}")) for n in ("1 thread", "2 threads"))
    ring = seconds.get((batch, "circlecut lian4, the same points as one ring, 1 thread"))
    if one and ring:
        line(
            "lian4, 100k × 8 polygons through the batch, against one ring of the same points", one / ring, 1.5, "lower"
        )
    if one and two:
        line("lian4, 100k × 8 polygons through the batch, 2 threads against 1", one / two, 1.6, "higher")
    for (name, levels), (used, needed) in memory.items():
        if levels == 5:
            line(f"peak memory of {name} at 5 levels, against input + output", used / needed, 1.3, "lower")
    return lines


def report(rows, memory, scaling, maps=None, arcs=None, cluster=None, hatch=None, covered=None) -> str:
    sol = _sol(rows, "(a) 1 level")
    lines = [
        "# circlecut benchmarks",
        "",
        f"Machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
        f"numpy {np.__version__}, circlecut {circlecut.__version__}. Median of repetitions; "
        "rates in millions of output points per second. Written by `make bench`.",
        "",
        "Speed of light (SOL): `bench/sol.c`, closed Chaikin levels over the 1M ring (one level: read n "
        "points, write 2n; five: each level into one of two buffers written before, the last into the "
        "output), normal and streaming stores, into an output written before and into a new numpy array "
        f"each call (which the allocator serves from memory it just freed); the fastest one-level rate: "
        f"{sol / 1e6:.0f} M/s. Each row's × SOL is against the fastest SOL of its workload (the one-level "
        "SOL where none was measured). circlecut's calls also pay for fresh memory the first time they write it.",
        "",
        "| workload | contender | median | M points/s | × SOL |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['workload']} | {r['contender']} | {r['seconds'] * 1e3:.2f} ms | {r['rate'] / 1e6:.1f} | "
            f"{r['rate'] / _sol(rows, r['workload']):.2f} |"
        )
    targets = _targets(rows, memory)
    if targets:
        lines += ["", "Targets, one thread, from this run:", "", *targets]
    per_point = {r["contender"]: r["seconds"] / r["points"] for r in rows if r["workload"] == "(a) 5 levels"}
    lian4 = per_point.get("circlecut lian4, 1 thread")
    if lian4:
        lines += [
            "",
            "The circle-average schemes (degree 3) against lian4, time per output point, 1M ring, 5 levels, "
            "one thread (target ≤ 2): "
            + ", ".join(
                f"{name} {per_point[f'circlecut {name}, 1 thread'] / lian4:.2f}×"
                for name in ("circle_spline", "incircle_spline")
                if f"circlecut {name}, 1 thread" in per_point
            )
            + ".",
        ]
    if memory:
        lines += [
            "",
            "Peak memory a call adds, against input + output bytes (1M ring, one thread):",
            "",
            "| scheme | levels | peak | input + output | ratio |",
            "|---|---|---|---|---|",
        ]
        for (name, levels), (used, needed) in memory.items():
            lines.append(
                f"| {name} | {levels} | {used / 2**20:.0f} MiB | {needed / 2**20:.0f} MiB | {used / needed:.2f} |"
            )
    if scaling:
        lines += [
            "",
            "Scaling, one thread, 4 levels: time against output size.",
            "",
            "| scheme | output points | time | ns per output point |",
            "|---|---|---|---|",
        ]
        for name, points, t in scaling:
            lines.append(f"| {name} | {points:.0e} | {t * 1e3:.1f} ms | {t / points * 1e9:.2f} |")
    if maps:
        lines += [
            "",
            f"(d) A whole map: Natural Earth's countries at 1:{maps['resolution']} (world-atlas) as GeoJSON, "
            f"{maps['vertices']:,} vertices, {maps['bytes'] / 2**20:.1f} MiB of text; `circlecut.smooth` on "
            "the parsed document, output points, output text (compact JSON) and the peak memory the call adds.",
            "",
            "| settings | median | output points | output text | peak memory |",
            "|---|---|---|---|---|",
        ]
        for label, t, points, text, used in maps["rows"]:
            lines.append(f"| {label} | {t:.2f} s | {points:,} | {text / 2**20:.1f} MiB | {used / 2**20:.0f} MiB |")
        times = {label: t for label, t, *_ in maps["rows"]}
        lines.append("")
        for on in ("on", "off"):
            by_levels, by_tolerance = (
                times[f"lian4, 3 levels, topology {on}"],
                times[f"lian4, tolerance 0.001°, topology {on}"],
            )
            ratio = by_tolerance / by_levels
            lines.append(
                f"- by tolerance against 3 levels, topology {on}: {ratio:.2f}× (target ≤ 2): "
                f"{'met' if ratio <= 2 else 'missed'}."
            )
        lines.append(
            f"- crossings into the native module for the document by tolerance: {maps['crossings']} "
            f"(target ≤ 60): {'met' if maps['crossings'] <= 60 else 'missed'}."
        )
    if arcs:
        lines += [
            "",
            "(e) Arc splines (`subdivide(..., arcs=True)`) against the polyline of the same tolerance (lian4, "
            "levels by tolerance, Douglas–Peucker thinned), and against an independent greedy fitter "
            "(ArcWelder's three-point method, without the tangent condition, tests/greedy_arcs.py) on the limit "
            "curve: primitives of each, the polyline's ratio to the arcs (target ≥ 5), the arcs' to the greedy "
            "fitter's (target ≤ 1.3), and the time of the first two over the whole set.",
            "",
            "| data | tolerance | polyline segments | arc spline pieces | greedy pieces | segments / pieces "
            "| pieces / greedy | polyline time | arcs time |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        for label, tolerance, segments, pieces, greedy, polyline_time, arc_time in arcs:
            lines.append(
                f"| {label} | {tolerance:g} | {segments:,} | {pieces:,} | {greedy:,} | "
                f"{segments / max(pieces, 1):.2f} | {pieces / max(greedy, 1):.2f} | "
                f"{polyline_time:.2f} s | {arc_time:.2f} s |"
            )
    if cluster:
        lines += [
            "",
            f"(f) A made coverage (a jittered grid, rows in grid order) as a GeoParquet of "
            f"{cluster[0]['partitions']} partitions, read, smoothed (lian4, 2 levels) and written: by one "
            "process, and on a Dask LocalCluster of 2 worker processes (one thread each), topology on and "
            "off. Peaks: the resident high-water marks of the one process (what the work adds), of the "
            "driver and of the largest worker. Same: the cluster's output equals the one process's, bit "
            "for bit (with topology off, borders are not kept shared and it differs by design).",
            "",
            "| vertices | engine | topology | median | speed-up | driver peak | worker peak | same |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for size in cluster:
            single = size["rows"][0][2]
            for label, topology, t, driver, peak, same in size["rows"]:
                mark = "" if topology == "" else ("on" if topology else "off")
                lines.append(
                    f"| {size['vertices']:,} | {label} | {mark} | {t:.2f} s | {single / t:.2f} | "
                    + ("" if driver is None else f"{driver / 2**20:.0f} MiB")
                    + f" | {peak / 2**20:.0f} MiB | {'yes' if same else 'no'} |"
                )
    if hatch:
        ratio = hatch["reduce"] / hatch["keep"]
        lines += [
            "",
            f"(g) The validity check on a hatch: one MultiLineString of {hatch['rows']:,} zigzag rows "
            f"({hatch['vertices']:,} vertices) over one x-range, none crossing, lian4 at 2 levels.",
            "",
            "| on_invalid | median |",
            "|---|---|",
            f"| keep (no check) | {hatch['keep']:.2f} s |",
            f"| reduce (checked) | {hatch['reduce']:.2f} s |",
            "",
            f"- checked against unchecked: {ratio:.2f}× (target ≤ 3): {'met' if ratio <= 3 else 'missed'}.",
        ]
    if covered:
        lines += [
            "",
            "(h) GeoParquet coverages read, smoothed (lian4, 2 levels) and written by the CLI in this process. "
            "The baseline is geopandas reading the input and writing the output (circlecut's smoothed file, read "
            "back: four times the input's points); geopandas reading and writing the input alone is shown too.",
        ]
        for data in covered:
            baseline = data["read"] + data["write"]
            lines += [
                "",
                f"{data['label']}: {data['vertices']:,} vertices in, {data['output']:,} out.",
                "",
                "| run | median | against geopandas (read input + write output) "
                "| against geopandas (read + write input) |",
                "|---|---|---|---|",
                f"| geopandas read input + write output | {baseline:.2f} s ({data['read']:.2f} + {data['write']:.2f}) "
                f"| 1.0× | {baseline / data['same']:.1f}× |",
                f"| geopandas read + write input | {data['same']:.2f} s | {data['same'] / baseline:.1f}× | 1.0× |",
            ]
            for label, t in data["rows"]:
                lines.append(f"| {label} | {t:.2f} s | {t / baseline:.1f}× | {t / data['same']:.1f}× |")
            ratio = data["rows"][0][1] / baseline
            lines += [
                "",
                f"- topology on against geopandas reading the input and writing the output: {ratio:.1f}× "
                f"(target ≤ 3): {'met' if ratio <= 3 else 'missed'}.",
            ]
    peers_seen = {r["contender"] for r in rows}
    missing = [
        name
        for name, key in (
            ("PostGIS", "PostGIS ST_ChaikinSmoothing"),
            ("shapelysmooth", "shapelysmooth chaikin_smooth"),
            ("turf", "turf polygonSmooth (Node)"),
        )
        if key not in peers_seen
    ]
    if missing:
        lines += ["", f"Not measured in this run: {', '.join(missing)} (not installed, or `--smoke`).", ""]
    else:
        lines += [""]
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
