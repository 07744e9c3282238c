"""GIS datasets in and out (GeoParquet, GeoPackage, Shapefile, FlatGeobuf), here and on a Dask
cluster: attributes and CRS kept, the cluster's result equal to the single machine's bit for bit,
shared borders kept across partitions, bad input refused in one line with nothing left behind.

The data: Natural Earth's countries (npm world-atlas, fetched once, cached under out/data), whose
borders run across partitions.
"""

import json
import os
import re
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

geopandas = pytest.importorskip("geopandas")
shapely = pytest.importorskip("shapely")
pytest.importorskip("pyarrow")
pytest.importorskip("pyogrio")

import circlecut
import realdata
from circlecut.formats import datasets
from circlecut.formats.files import TEMP_PREFIX
from circlecut.integrations import shapely as geo
from support import writing

EXE = Path(sys.executable).with_name("circlecut")


def _cli(*args, cwd=None):
    command = [str(EXE)] if EXE.exists() else [sys.executable, "-m", "circlecut.cli"]
    return subprocess.run(command + [str(a) for a in args], capture_output=True, text=True, timeout=300, cwd=cwd)


@pytest.fixture(scope="module")
def countries():
    """world-atlas's 110m countries as a GeoDataFrame with attributes and a CRS, sorted so that
    neighbours fall into different partitions."""
    document = realdata.countries("110m")
    features = [f for f in document["features"] if f["geometry"]]
    frame = geopandas.GeoDataFrame(
        {"name": [f["properties"]["name"] for f in features]},
        geometry=shapely.from_geojson([json.dumps(f["geometry"]) for f in features]),
        crs="EPSG:4326",
    )
    frame = frame.sort_values("name").reset_index(drop=True)
    frame["rank"] = np.arange(len(frame), dtype=np.int64)
    return frame


def _identical(a, b):
    return len(a) == len(b) and all(shapely.equals_identical(x, y) for x, y in zip(a.geometry, b.geometry))


def _shared_border_defects(frame):
    return int((~shapely.is_empty(shapely.coverage_invalid_edges(np.asarray(frame.geometry.array)))).sum())


# -- formats -----------------------------------------------------------------------------------------


@pytest.mark.parametrize("extension", [".parquet", ".gpkg", ".shp", ".fgb"])
def test_a_dataset_round_trips_its_attributes_and_crs(tmp_path, countries, extension):
    source = tmp_path / f"in{extension}"
    datasets.write(countries, str(source))
    # FlatGeobuf writes its features in the order of its spatial index.
    again = datasets.read(str(source)).sort_values("rank").set_index(countries.index)
    assert again.crs == countries.crs
    assert list(again["name"]) == list(countries["name"]) and list(again["rank"]) == list(countries["rank"])
    # Shapefile and FlatGeobuf may store a polygon as a multipolygon: the shapes are the same.
    assert all(shapely.equals(a, b) for a, b in zip(again.geometry, countries.geometry))
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")], "no staging folder left"


@pytest.mark.parametrize("target", ["out.parquet", "out.gpkg", "out.shp", "out.fgb"])
def test_the_cli_smooths_a_dataset_into_any_other_keeping_borders_attributes_and_crs(tmp_path, countries, target):
    source = tmp_path / "in.parquet"
    countries.to_parquet(source)
    result = _cli("smooth", source, "-o", tmp_path / target, "--levels", "3")
    assert result.returncode == 0, result.stderr
    out = datasets.read(str(tmp_path / target)).sort_values("rank").set_index(countries.index)
    expected = geo.smooth(countries, "lian4", 3)
    assert out.crs == countries.crs and list(out["name"]) == list(countries["name"])
    assert all(shapely.equals_exact(a, b, 0) or shapely.equals(a, b) for a, b in zip(out.geometry, expected.geometry))
    assert _shared_border_defects(out) <= _shared_border_defects(countries)


def test_a_shapefile_written_again_leaves_no_stale_files(tmp_path, countries):
    target = tmp_path / "out.shp"
    datasets.write(countries, str(target))
    (tmp_path / "out.qix").write_text("an index of an older dataset")
    datasets.write(countries.iloc[:5], str(target))
    assert len(datasets.read(str(target))) == 5
    assert not (tmp_path / "out.qix").exists()


@pytest.mark.parametrize(
    "args, message",
    [
        (["missing.parquet", "-o", "out.parquet"], "missing.parquet: no such file"),
        (["junk.parquet", "-o", "out.parquet"], "junk.parquet: cannot read it"),
        (["in.parquet", "-o", "out.json"], "read from and written to a dataset"),
        (["in.parquet", "-o", "out.parquet", "--arcs", "--tolerance", "0.1"], "have no arcs"),
        (["in.parquet", "-o", "out.parquet", "--workers", "2"], "go with --engine dask"),
        (["in.parquet", "-o", "out.parquet", "--engine", "dask", "--workers", "0"], "--workers must be from 1 to"),
        (["in.parquet", "-o", "out.parquet", "--engine", "dask", "--workers", "10" + "0" * 19], "(4 per core), got 1"),
        (["in.json", "-o", "out.json", "--engine", "dask"], "are for datasets"),
    ],
)
def test_bad_dataset_input_exits_2_with_one_line_and_writes_nothing(tmp_path, countries, args, message):
    countries.iloc[:3].to_parquet(tmp_path / "in.parquet")
    (tmp_path / "junk.parquet").write_text("not a parquet file")
    (tmp_path / "in.json").write_text("[[0, 0], [1, 0], [0, 1]]")
    result = _cli("smooth", *args, cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    assert message in result.stderr and len(result.stderr.strip().splitlines()) == 1, result.stderr
    assert not (tmp_path / "out.parquet").exists() and not (tmp_path / "out.json").exists()


def test_an_output_name_of_255_bytes_is_written(tmp_path, countries):
    countries.iloc[:3].to_parquet(tmp_path / "in.parquet")
    for extension in (".parquet", ".gpkg", ".shp"):
        name = "n" * (255 - len(extension) - (4 if extension == ".shp" else 0)) + extension  # .shp: room for .cpg
        result = _cli("smooth", tmp_path / "in.parquet", "-o", tmp_path / name, cwd=tmp_path)
        assert result.returncode == 0, result.stderr
        read = geopandas.read_parquet if extension == ".parquet" else geopandas.read_file
        assert len(read(tmp_path / name)) == 3


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP])
def test_a_dataset_write_stopped_by_a_signal_leaves_the_old_dataset_and_no_staging_folder(tmp_path, countries, signum):
    countries.to_parquet(tmp_path / "in.parquet")
    (tmp_path / "out.gpkg").write_text("precious")
    command = [str(EXE)] if EXE.exists() else [sys.executable, "-m", "circlecut.cli"]
    argv = ["smooth", "in.parquet", "-o", "out.gpkg", "--levels", "7", "--max-points", "20000000"]
    process = writing([*command, *argv], tmp_path, seconds=120, cwd=tmp_path)
    process.send_signal(signum)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode != 0 and "Traceback" not in stderr, stderr
    assert (tmp_path / "out.gpkg").read_text() == "precious"
    assert sorted(os.listdir(tmp_path)) == ["in.parquet", "out.gpkg"]


def test_a_shapefile_is_replaced_whole_or_not_at_all(tmp_path, countries, monkeypatch):
    old = tmp_path / "out.shp"
    countries.iloc[:2].to_file(old)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    real_replace, failed = os.replace, []

    def failing_replace(source, target):
        # The new .shp, the last file moved in, cannot be (once): the parts before it go back out.
        if str(source).endswith("dataset.shp") and not failed:
            failed.append(target)
            raise PermissionError(13, "Permission denied")
        return real_replace(source, target)

    monkeypatch.setattr(os, "replace", failing_replace)
    with pytest.raises(PermissionError):
        datasets.write(countries.iloc[:5], str(old))
    monkeypatch.undo()
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before
    datasets.write(countries.iloc[:5], str(old))
    assert len(geopandas.read_file(old)) == 5 and not [n for n in os.listdir(tmp_path) if n.startswith(TEMP_PREFIX)]


@pytest.mark.slow
def test_nothing_is_lost_without_a_word(tmp_path, countries):
    """A cut-off .shp, a .prj GDAL cannot read, text longer than a .dbf holds, FlatGeobuf's index order:
    each refused or warned of in one line, and rows keep their order in every format."""
    frame = countries.assign(row=range(len(countries)), note=["x" * 300] + ["y"] * (len(countries) - 1))
    frame.to_parquet(tmp_path / "in.parquet")
    frame.to_file(tmp_path / "in.shp")
    for name in ("out.fgb", "out.gpkg", "out.parquet"):
        assert _cli("smooth", "in.parquet", "-o", name, cwd=tmp_path).returncode == 0
        read = geopandas.read_parquet if name.endswith(".parquet") else geopandas.read_file
        assert read(tmp_path / name)["row"].tolist() == list(range(len(countries))), name
    result = _cli("smooth", "in.parquet", "-o", "out.shp", cwd=tmp_path)
    assert result.returncode == 0
    assert result.stderr == (
        "circlecut: warning: out.shp: column 'note' has text of up to 300 bytes, and a Shapefile keeps 254: "
        "it is cut (write .gpkg or .parquet to keep it whole)\n"
    )
    for part in ("shp", "shx", "dbf"):
        (tmp_path / f"cut.{part}").write_bytes((tmp_path / f"in.{part}").read_bytes())
    with open(tmp_path / "cut.shp", "r+b") as handle:
        handle.truncate(os.path.getsize(tmp_path / "in.shp") - 50)
    result = _cli("smooth", "cut.shp", "-o", "cut.gpkg", cwd=tmp_path)
    assert result.returncode == 2 and "cut.shp: truncated or damaged: its header says" in result.stderr
    (tmp_path / "in.prj").write_text("garbage")
    result = _cli("smooth", "in.shp", "-o", "prj.gpkg", cwd=tmp_path)
    assert result.returncode == 2 and "in.shp: its .prj is not a coordinate system GDAL can read" in result.stderr
    assert not (tmp_path / "cut.gpkg").exists() and not (tmp_path / "prj.gpkg").exists()


def test_a_dataset_output_goes_through_a_link_and_never_over_a_fifo(tmp_path, countries):
    countries.iloc[:3].to_parquet(tmp_path / "in.parquet")
    (tmp_path / "real.gpkg").write_text("old")
    (tmp_path / "link.gpkg").symlink_to("real.gpkg")
    assert _cli("smooth", "in.parquet", "-o", "link.gpkg", cwd=tmp_path).returncode == 0
    assert (tmp_path / "link.gpkg").is_symlink() and len(geopandas.read_file(tmp_path / "real.gpkg")) == 3
    os.mkfifo(tmp_path / "fifo.gpkg")
    result = _cli("smooth", "in.parquet", "-o", "fifo.gpkg", cwd=tmp_path)
    assert result.returncode == 2 and "cannot write fifo.gpkg: it is not a regular file" in result.stderr
    assert (tmp_path / "fifo.gpkg").is_fifo()


# -- Dask --------------------------------------------------------------------------------------------

dask_geopandas = pytest.importorskip("dask_geopandas")
dask = pytest.importorskip("dask")
distributed = pytest.importorskip("distributed")

from circlecut.integrations import dask as cluster_smoothing


@pytest.fixture(scope="module")
def client():
    """A real cluster: two worker processes, one thread each."""
    import logging

    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0", silence_logs=logging.CRITICAL
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        yield client


@pytest.mark.slow
@pytest.mark.parametrize("topology", [True, False])
@pytest.mark.parametrize(
    "settings",
    [{"scheme": "lian4", "levels": 3}, {"scheme": "chaikin", "tolerance": 0.01}],
    ids=["levels", "tolerance"],
)
def test_the_cluster_gives_the_single_machine_result_bit_for_bit(tmp_path, client, countries, topology, settings):
    path = tmp_path / "in.parquet"
    dask_geopandas.from_geopandas(countries, npartitions=16).to_parquet(path)
    ddf = dask_geopandas.read_parquet(path)
    assert ddf.npartitions == 16
    single = geo.smooth(countries, topology=topology, **settings)
    out = cluster_smoothing.smooth(ddf, topology=topology, **settings)
    assert isinstance(out, dask_geopandas.GeoDataFrame)
    frame = out.compute()
    assert _identical(frame, single)
    assert list(frame["name"]) == list(countries["name"]) and frame.crs == countries.crs
    defects = _shared_border_defects(frame)
    if topology:
        assert defects <= _shared_border_defects(countries), "borders across partitions stay shared"
    else:
        assert defects > 100, "smoothed alone, neighbours' borders part"


def _made_coverage(side):
    """A coverage of side × side jittered cells whose sides are cut in three, neighbours sharing every
    border point exactly; rows in grid order, so that partition cuts run along shared borders."""

    def jitter(u, v):
        h = np.sin(u * 12.9898 + v * 78.233) * 43758.5453
        return (h - np.floor(h) - 0.5) * 0.3

    cells = []
    for i in range(side):
        for j in range(side):
            corners = [(3 * i, 3 * j), (3 * i + 3, 3 * j), (3 * i + 3, 3 * j + 3), (3 * i, 3 * j + 3)]
            u = np.array(
                [
                    (ax + (bx - ax) // 3 * m, ay + (by - ay) // 3 * m)
                    for s, (ax, ay) in enumerate(corners)
                    for (bx, by) in [corners[(s + 1) % 4]]
                    for m in range(3)
                ],
                dtype=float,
            )
            cells.append(
                shapely.Polygon((u + np.column_stack([jitter(u[:, 0], u[:, 1]), jitter(u[:, 1], u[:, 0])])) / 3)
            )
    return geopandas.GeoDataFrame({"cell": np.arange(side * side)}, geometry=cells, crs="EPSG:3857")


@pytest.mark.slow
@pytest.mark.parametrize("partitions", [2, 7])
def test_a_made_coverage_cut_into_partitions_keeps_its_borders_across_the_cuts(tmp_path, client, partitions):
    frame = _made_coverage(14)
    assert shapely.coverage_is_valid(np.asarray(frame.geometry.array))
    path = tmp_path / "in.parquet"
    dask_geopandas.from_geopandas(frame, npartitions=partitions).to_parquet(path)
    ddf = dask_geopandas.read_parquet(path)
    assert ddf.npartitions == partitions
    single = geo.smooth(frame, "lian4", 3)
    out = cluster_smoothing.smooth(ddf, "lian4", 3).compute()
    assert _identical(out, single)
    assert shapely.coverage_is_valid(np.asarray(out.geometry.array)), "the borders across the cuts stay shared"
    alone = cluster_smoothing.smooth(ddf, "lian4", 3, topology=False).compute()
    assert not shapely.coverage_is_valid(np.asarray(alone.geometry.array)), "smoothed alone, the cuts would part"


@pytest.mark.slow
@settings(max_examples=8, deadline=None)
@given(
    order=st.permutations(range(64)),
    partitions=st.integers(1, 12),
    scheme=st.sampled_from(["dlg4", "quintic", "lian4"]),
)
def test_a_maps_result_depends_neither_on_its_row_order_nor_on_its_partitions(order, partitions, scheme):
    # Borders run in a direction of their own points, not of the first ring that has them: each
    # polygon comes out the same, bit for bit, however the rows are ordered and cut. (dlg4 and
    # quintic give other bits run backwards, so a border's direction shows.)
    frame = _made_coverage(8)
    shuffled = frame.iloc[list(order)]
    expected = geo.smooth(frame, scheme, 2).geometry
    alone = geo.smooth(shuffled, scheme, 2).geometry
    with dask.config.set(scheduler="synchronous"):
        cut = cluster_smoothing.smooth(dask_geopandas.from_geopandas(shuffled, npartitions=partitions), scheme, 2)
        parts = cut.compute().geometry
    for result in (alone, parts):
        assert all(shapely.equals_identical(result.loc[i], expected.loc[i]) for i in shuffled.index)


@pytest.mark.slow
def test_a_cluster_of_separate_processes_reads_and_writes_fsspec_urls(tmp_path, external_cluster, countries):
    source, target = tmp_path / "in.parquet", tmp_path / "out.parquet"
    dask_geopandas.from_geopandas(countries, npartitions=4).to_parquet(source)
    result = _cli(
        "smooth",
        f"file://{source}",
        "-o",
        f"file://{target}",
        "--levels",
        "2",
        "--engine",
        "dask",
        "--scheduler",
        external_cluster["address"],
    )
    assert result.returncode == 0, result.stderr
    assert _identical(geopandas.read_parquet(target), geo.smooth(countries, "lian4", 2))


@pytest.mark.slow
def test_the_cli_on_a_local_cluster_writes_what_the_single_machine_writes(tmp_path, countries):
    source = tmp_path / "in.parquet"
    dask_geopandas.from_geopandas(countries, npartitions=8).to_parquet(source)
    here = _cli("smooth", source, "-o", tmp_path / "here.parquet", "--levels", "2")
    there = _cli(
        "smooth", source, "-o", tmp_path / "there.parquet", "--levels", "2", "--engine", "dask", "--workers", "2"
    )
    assert here.returncode == 0 and there.returncode == 0, here.stderr + there.stderr
    # Dask writes a folder of parts: the command says so, and gives it the modes a folder has.
    parts = sorted((tmp_path / "there.parquet").iterdir())
    assert f"there.parquet is a folder of {len(parts)} Parquet parts" in there.stderr, there.stderr
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE((tmp_path / "there.parquet").stat().st_mode) == 0o777 & ~umask
    assert {stat.S_IMODE(p.stat().st_mode) for p in parts} == {0o666 & ~umask}
    a, b = geopandas.read_parquet(tmp_path / "here.parquet"), geopandas.read_parquet(tmp_path / "there.parquet")
    assert _identical(a, b) and a.crs == b.crs and list(b["name"]) == list(countries["name"])
    again = _cli(
        "smooth", source, "-o", tmp_path / "there.parquet", "--levels", "1", "--engine", "dask", "--workers", "1"
    )
    assert again.returncode == 0, again.stderr
    assert _identical(geopandas.read_parquet(tmp_path / "there.parquet"), geo.smooth(countries, "lian4", 1))
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")], "no staging folder left"


@pytest.mark.slow
@pytest.mark.parametrize("topology", [[], ["--no-topology"]], ids=["topology", "no-topology"])
def test_a_bad_geometry_in_a_partition_is_named_by_file_partition_and_feature(tmp_path, countries, topology):
    frame = countries.copy()
    broken = shapely.Polygon([(0, 0), (1, 0), (1, np.nan), (0, 1)])
    frame.loc[30, "geometry"] = broken
    source = tmp_path / "bad.parquet"
    dask_geopandas.from_geopandas(frame, npartitions=4).to_parquet(source)
    out = tmp_path / "out.parquet"
    result = _cli("smooth", source, "-o", out, "--engine", "dask", "--workers", "2", *topology)
    assert result.returncode == 2, result.stderr
    line = result.stderr.strip()
    assert len(line.splitlines()) == 1, line
    partition = 30 // (len(frame) // 4 + (len(frame) % 4 > 0))
    assert f"bad.parquet: geometry 30 (partition {partition})" in line and "non-finite" in line, line
    assert not out.exists() and not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


@pytest.mark.slow
def test_an_unknown_scheduler_is_refused_in_one_line(tmp_path, countries):
    countries.iloc[:3].to_parquet(tmp_path / "in.parquet")
    out = tmp_path / "out.parquet"
    result = _cli("smooth", tmp_path / "in.parquet", "-o", out, "--engine", "dask", "--scheduler", "tcp://127.0.0.1:9")
    assert result.returncode == 2 and len(result.stderr.strip().splitlines()) == 1, result.stderr
    assert "--scheduler tcp://127.0.0.1:9: cannot reach the Dask scheduler" in result.stderr
    assert not out.exists()


@pytest.mark.parametrize(
    "address, message",
    [
        ("tls://10.0.0.5:8786", "circlecut connects over tcp:// (got tls://)"),
        ("ucx://10.0.0.5:8786", "circlecut connects over tcp:// (got ucx://)"),
        ("inproc://x", "circlecut connects over tcp:// (got inproc://)"),
        ("tcp://127.0.0.1:99999", "give tcp://HOST:PORT, a port from 1 to 65535"),
        ("tcp://127.0.0.1", "give tcp://HOST:PORT"),
    ],
)
def test_a_scheduler_address_circlecut_cannot_use_is_refused_at_once(address, message):
    with pytest.raises(circlecut.InputError, match=re.escape(f"--scheduler {address}: {message}")):
        cluster_smoothing._connect(distributed, address)


def test_a_peer_that_accepts_and_never_answers_is_given_up_on(monkeypatch):
    import socket

    monkeypatch.setattr(cluster_smoothing, "CONNECT_SECONDS", 2.0)
    with socket.socket() as silent:
        silent.bind(("127.0.0.1", 0))
        silent.listen(8)
        address = f"tcp://127.0.0.1:{silent.getsockname()[1]}"
        started = time.monotonic()
        with pytest.raises(circlecut.InputError, match="no answer within 2 s"):
            cluster_smoothing._connect(distributed, address)
        assert time.monotonic() - started < 10


@pytest.mark.slow
def test_a_scheduler_given_by_address_is_used(tmp_path, client, countries):
    source = tmp_path / "in.parquet"
    countries.to_parquet(source)
    result = _cli(
        "smooth", source, "-o", tmp_path / "out.parquet", "--engine", "dask", "--scheduler", client.scheduler.address
    )
    assert result.returncode == 0, result.stderr
    assert _identical(geopandas.read_parquet(tmp_path / "out.parquet"), geo.smooth(countries, "lian4", 1))


@pytest.fixture
def external_cluster(tmp_path):
    """A scheduler and one worker, each a process of its own as on a real cluster (the worker without
    a nanny, so that one killed stays dead); yields their processes and the scheduler's address."""
    dask = Path(sys.executable).with_name("dask")
    file = tmp_path / "scheduler.json"
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).parent)}  # the workers unpickle support's rule
    quiet = {"env": env, "stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    scheduler = subprocess.Popen(
        [dask, "scheduler", "--scheduler-file", file, "--port", "0", "--dashboard-address", ":0"], **quiet
    )
    worker = subprocess.Popen(
        [dask, "worker", "--scheduler-file", file, "--nthreads", "1", "--no-nanny", "--dashboard-address", ":0"],
        **quiet,
    )
    try:
        deadline = time.monotonic() + 60
        while not file.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        time.sleep(0.5)  # the file is written before it is complete
        address = json.loads(file.read_text())["address"]
        with distributed.Client(address, timeout="30s") as client:
            client.wait_for_workers(1, timeout=60)
        yield {"scheduler": scheduler, "worker": worker, "address": address}
    finally:
        for process in (worker, scheduler):
            process.kill()
            process.wait()


@pytest.mark.slow
@pytest.mark.parametrize(
    "killed, message",
    [
        # Killed with its task, or before the task reached it (then the cluster has no worker).
        ("worker", r"the Dask cluster (lost the workers running the job|has had no worker for 3 s \(.*)"),
        ("scheduler", r"the Dask scheduler stopped answering"),
    ],
)
def test_a_cluster_that_dies_mid_run_ends_it_in_one_line_leaving_nothing(
    tmp_path, external_cluster, capfd, monkeypatch, killed, message
):
    import threading

    from support import slow_midpoints

    monkeypatch.setattr(cluster_smoothing, "NO_WORKER_SECONDS", 3.0)
    source, target = tmp_path / "in.parquet", tmp_path / "out.parquet"
    geopandas.GeoDataFrame(geometry=[shapely.box(3 * i, 0, 3 * i + 1, 1) for i in range(40)]).to_parquet(source)
    rule = circlecut.NonlinearScheme("slow", 2, slow_midpoints, vertex_slots=1)  # 0.2 s a curve: 8 s of work
    ended = {}

    def run():
        try:
            cluster_smoothing.smooth_file(
                str(source), str(target), rule, circlecut.Options(levels=1), scheduler=external_cluster["address"]
            )
        except BaseException as error:
            ended["error"] = error

    thread = threading.Thread(target=run)
    started = time.monotonic()
    thread.start()
    time.sleep(2)
    external_cluster[killed].kill()
    thread.join(60)
    assert not thread.is_alive(), "the run waits on a dead cluster"
    assert time.monotonic() - started < 40
    error = ended.get("error")
    assert isinstance(error, circlecut.InputError), repr(error)
    assert re.fullmatch(re.escape(f"--scheduler {external_cluster['address']}: ") + message, str(error)), str(error)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in.parquet", "scheduler.json"], "nothing is left behind"
    assert "distributed" not in capfd.readouterr().err, "distributed's own log lines reach the terminal"


def test_a_cluster_without_workers_is_given_up_on(tmp_path, monkeypatch, client):
    # `client`, another cluster's with workers, is this process's current client: the run must still
    # go to the scheduler it was given.
    import logging

    monkeypatch.setattr(cluster_smoothing, "NO_WORKER_SECONDS", 2.0)
    source = tmp_path / "in.parquet"
    geopandas.GeoDataFrame(geometry=[shapely.box(0, 0, 1, 1)]).to_parquet(source)
    with distributed.LocalCluster(n_workers=0, dashboard_address=":0", silence_logs=logging.CRITICAL) as cluster:
        started = time.monotonic()
        with pytest.raises(circlecut.InputError, match="the Dask cluster has had no worker for 2 s"):
            cluster_smoothing.smooth_file(
                str(source),
                str(tmp_path / "out.parquet"),
                circlecut.scheme("chaikin"),
                circlecut.Options(levels=1),
                scheduler=cluster.scheduler_address,
            )
        assert time.monotonic() - started < 20
    assert [p.name for p in tmp_path.iterdir()] == ["in.parquet"]


@pytest.mark.slow
def test_ctrl_c_during_a_local_dask_run_ends_it_in_one_line_leaving_nothing(tmp_path, countries):
    """Ctrl-C while the workers smooth: the command ends with its one line, exit 130, and no staging
    folder; no traceback of distributed's unread tasks. Measured alone: 0.7–0.9 s from the signal to
    the exit; the bound leaves room for a loaded test machine."""
    countries.to_parquet(tmp_path / "in.parquet")
    command = [str(EXE)] if EXE.exists() else [sys.executable, "-m", "circlecut.cli"]
    argv = ["smooth", "in.parquet", "-o", "out.parquet", "--engine", "dask", "--workers", "2", "--levels", "8"]
    process = subprocess.Popen(
        [*command, *argv, "--max-points", "100000000"],
        cwd=tmp_path,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),  # as from a terminal
    )
    deadline = time.monotonic() + 120
    while process.poll() is None and time.monotonic() < deadline:
        if any(name.startswith(TEMP_PREFIX) for name in os.listdir(tmp_path)):
            break  # the workers are writing the parts
        time.sleep(0.05)
    assert process.poll() is None, "the run ended before it could be interrupted"
    time.sleep(0.5)
    sent = time.monotonic()
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=60)
    answered = time.monotonic() - sent
    assert process.returncode == 130 and stderr == "circlecut: interrupted\n", stderr
    assert answered < 2.0, f"Ctrl-C answered after {answered:.2f} s"
    assert sorted(os.listdir(tmp_path)) == ["in.parquet"]


def test_a_write_error_names_the_output_not_the_staging_folder(tmp_path, countries, monkeypatch):
    def failing(self, path, *args, **kwargs):
        raise OSError(f"{path}: No space left on device")  # as GDAL words it, with the file it wrote

    monkeypatch.setattr(geopandas.GeoDataFrame, "to_file", failing)
    target = tmp_path / "out.gpkg"
    with pytest.raises(circlecut.FormatError) as caught:
        datasets.write(countries.iloc[:3], str(target))
    message = str(caught.value)
    assert message == f"{target}: cannot write it as GPKG: {target}: No space left on device", message
    assert TEMP_PREFIX not in message and os.listdir(tmp_path) == []
