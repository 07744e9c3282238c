"""Dask (optional extra ``circlecut[dask]``): a dask-geopandas GeoDataFrame smoothed by a cluster,
with the same result, bit for bit, as ``integrations.shapely.smooth`` gives on one machine.

- With ``topology`` off, every partition is smoothed where it lies (``map_partitions``), through the
  batch API; nothing but the result leaves the workers.
- With ``topology`` on (the default), borders may be shared across partitions. No geometry moves:
  each partition says what it sees of its vertices (``bordergraph.summary``: whether each is a
  junction there, its neighbours, how many rings run through it), split by a hash of the vertex
  into one bucket per partition; each bucket is merged on its own (``_native.merge_summaries``),
  which finds the junctions and shared vertices a partition cannot see alone; and each partition
  then builds its own border graph knowing them and smooths it where it lies. A border both sides
  of a cut hold runs the same way on both (its canonical direction) and smooths to the same points.
  The driver builds the task graph and holds no geometry.

Errors name the geometry by its index and its partition: ``geometry 12 (partition 3): ...``.
The levels run on whatever scheduler Dask has (a ``distributed.Client`` when one is active).
"""

from __future__ import annotations

import contextlib
import logging
import os
import threading
import time
import warnings
from concurrent.futures import CancelledError
from typing import Any

import numpy as np

from .. import _native
from ..errors import InputError, MissingDependencyError
from ..options import Options
from ..subdivision import resolve_scheme
from . import shapely as shapely_integration


def _dask() -> Any:
    try:
        import dask
        import dask_geopandas
    except ImportError:
        raise MissingDependencyError(
            "circlecut.integrations.dask needs the optional extra: pip install 'circlecut[dask]' "
            "(dask, distributed, dask-geopandas)"
        ) from None
    return dask, dask_geopandas


class Where:
    """How errors name a geometry: its index label and its partition."""

    __slots__ = ("index", "partition")

    def __init__(self, index: Any, partition: int):
        self.index, self.partition = index, partition

    def __repr__(self) -> str:
        return f"{self.index!r} (partition {self.partition})"


def smooth(
    ddf: Any, scheme: Any = "lian4", levels: int | None = None, *, options: Options | None = None, **settings: Any
) -> Any:
    """A dask-geopandas GeoDataFrame with every line and ring smoothed (the ``dask`` extra).

    Lazy: nothing is computed until the result is. With topology on, the result equals
    ``integrations.shapely.smooth`` of the whole frame, bit for bit, when no line or ring of one
    partition meets another partition's inside a segment (that would be noded on one machine)
    and no border at a partition cut is held back to keep the geometry valid (docs/datasets.md).

    Parameters
    ----------
    ddf : dask_geopandas.GeoDataFrame
        The data.
    scheme : str or Scheme or NonlinearScheme, default "lian4"
        A name from ``schemes()`` or a scheme object.
    levels : int, optional
        Levels of subdivision, as for ``subdivide``.
    options : Options, optional
        Settings to start from; keywords in ``settings`` change them.
    **settings
        The settings of ``circlecut.smooth``.

    Returns
    -------
    dask_geopandas.GeoDataFrame
        A new one with the same partitions, columns and CRS.

    Raises
    ------
    InputError
        Data that is not a dask-geopandas GeoDataFrame; a bad geometry, named by its index and
        partition.

    Examples
    --------
    >>> import dask_geopandas, geopandas, shapely
    >>> from circlecut.integrations.dask import smooth
    >>> frame = geopandas.GeoDataFrame(geometry=[shapely.box(0, 0, 1, 1)] * 4)
    >>> lazy = smooth(dask_geopandas.from_geopandas(frame, npartitions=2), "chaikin", 2, topology=False)
    >>> [len(g.exterior.coords) for g in lazy.compute().geometry]
    [17, 17, 17, 17]
    """
    dask, dask_geopandas = _dask()
    chosen, opts = resolve_scheme(scheme, levels, options, settings)
    if not isinstance(ddf, dask_geopandas.GeoDataFrame):
        raise InputError(f"expected a dask-geopandas GeoDataFrame, got {type(ddf).__name__}")
    if not opts.topology:
        return ddf.map_partitions(_smooth_partition, chosen, opts, meta=ddf._meta)
    parts = ddf.to_delayed()
    count = len(parts)
    buckets = min(count, BUCKETS)
    delayed = dask.delayed
    # 1. Each partition's curves as its border graph sees them, and the grid cells they cover.
    read = [delayed(_read, nout=2, pure=True)(part, opts.snap) for part in parts]
    footprints = [footprint for _, footprint in read]
    # 2. Each partition's segments in the cells of each other partition: what may meet its own there.
    near = [delayed(_near, nout=count, pure=True)(curves, footprints, q) for q, (curves, _) in enumerate(read)]
    # 3. Whether it has a vertex in common with itself or a nearby segment (the map is then noded,
    #    as on one machine), and what it sees of its vertices, in buckets by a hash of the vertex.
    seen = [
        delayed(_summary, nout=buckets + 1, pure=True)(curves, [near[q][p] for q in range(count)], buckets, p)
        for p, (curves, _) in enumerate(read)
    ]
    noded = delayed(_any, pure=True)([summary[buckets] for summary in seen])
    # 4. Each bucket merged: what each partition could not see alone.
    merged = [delayed(_merged, nout=count + 1, pure=True)([summary[b] for summary in seen]) for b in range(buckets)]
    # 5. Each partition smoothed where it lies.
    smoothed = [
        delayed(_smooth_knowing, pure=True)(
            part,
            chosen,
            opts,
            [merged[b][p] for b in range(buckets)],
            [merged[b][count] for b in range(buckets)],
            [near[q][p] for q in range(count)],
            noded,
            p,
        )
        for p, part in enumerate(parts)
    ]
    import dask.dataframe  # the submodule, beside dask itself

    return dask.dataframe.from_delayed(smoothed, meta=ddf._meta, divisions=ddf.divisions, verify_meta=False)


def smooth_file(
    source: str,
    target: str,
    chosen: Any,
    options: Options,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
) -> None:
    """A dataset file smoothed into another on a Dask cluster (the CLI's ``--engine dask``).

    GeoParquet is read by partitions (its files and row groups) and written by partitions into a
    folder moved into place when complete; the GDAL formats are read and written on the driver.

    Parameters
    ----------
    source : str
        The dataset to read (GeoParquet, GeoPackage, FlatGeobuf, Shapefile); a GeoParquet may be an
        fsspec URL (``s3://bucket/big.parquet``), read by each worker where it is.
    target : str
        Where to write; a GeoParquet target becomes a folder of part files (at an fsspec URL, written
        there part by part by the workers, not moved into place whole).
    chosen : Scheme or NonlinearScheme
        The scheme.
    options : Options
        The settings.
    scheduler : str, optional
        The address of a running scheduler (``tcp://host:8786``).
    workers : int, optional
        Without a scheduler: a ``distributed.LocalCluster`` of this many processes (default one
        per core), one thread each.

    Returns
    -------
    None
        The target is written.

    Raises
    ------
    InputError
        A source that cannot be read, a scheduler that does not answer, a bad geometry.

    Examples
    --------
    >>> import os, tempfile, geopandas, shapely, circlecut
    >>> from circlecut.integrations.dask import smooth_file
    >>> folder = tempfile.mkdtemp()
    >>> source, target = os.path.join(folder, "in.parquet"), os.path.join(folder, "out.parquet")
    >>> geopandas.GeoDataFrame(geometry=[shapely.box(0, 0, 1, 1)]).to_parquet(source)
    >>> smooth_file(source, target, circlecut.scheme("chaikin"), circlecut.Options(levels=2), workers=1)
    >>> [len(g.exterior.coords) for g in geopandas.read_parquet(target).geometry]
    [17]
    """
    _, dask_geopandas = _dask()
    import distributed

    cluster = None
    # A reader's warnings (NaN coordinates, say) are the workers' too; the error that follows says it once.
    os.environ.setdefault("PYTHONWARNINGS", "ignore::RuntimeWarning")
    if scheduler is not None:
        client = _connect(distributed, scheduler)
    else:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # e.g. that the dashboard's usual port is taken: it takes another
            cluster = distributed.LocalCluster(
                n_workers=workers or os.cpu_count() or 1,
                threads_per_worker=1,
                processes=True,
                dashboard_address=":0",
                silence_logs=logging.CRITICAL,
            )
        client = distributed.Client(cluster)
    where = f"--scheduler {scheduler}" if scheduler is not None else "the local Dask cluster"
    # distributed logs every lost connection at length, each module to its own logger; the run's
    # error says it in one line.
    names = ["distributed", *(n for n in logging.root.manager.loggerDict if n.startswith("distributed."))]
    levels = {name: logging.getLogger(name).level for name in names}
    for name in names:
        logging.getLogger(name).setLevel(logging.CRITICAL + 1)
    try:
        # This client runs the work, whichever other one the process has made current.
        with _Watch(client, where) as watch, client.as_current():
            try:
                _smooth_on(client, dask_geopandas, source, target, chosen, options)
            except Exception as exc:
                failure = watch.failed(exc)
                if failure is None:
                    raise
                raise failure from None
    finally:
        for name, level in levels.items():
            logging.getLogger(name).setLevel(level)
        with contextlib.suppress(Exception):
            client.close()
        if cluster is not None:
            with contextlib.suppress(Exception):
                cluster.close()


def _smooth_on(client: Any, dask_geopandas: Any, source: str, target: str, chosen: Any, options: Options) -> None:
    """``smooth_file``'s run on a connected client."""
    from ..formats import datasets
    from ..formats.files import staging_folder

    kind = datasets.kind(source)
    if not _is_url(source) and not os.path.exists(source):
        raise InputError("no such file", source=source)
    try:
        if kind == "parquet":
            ddf = dask_geopandas.read_parquet(source)
        else:
            ddf = dask_geopandas.from_geopandas(datasets.read(source), npartitions=_partitions(client))
    except InputError:
        raise
    except Exception as exc:
        raise InputError(f"cannot read it: {_first_line(exc.__cause__ or exc)}", source=source) from None
    out = smooth(ddf, chosen, options=options)
    if datasets.kind(target) == "parquet" and _is_url(target):
        # Object storage has no folder to move into place: the parts are written where they go.
        out.to_parquet(target)
    elif datasets.kind(target) == "parquet":
        with staging_folder(os.path.dirname(os.path.abspath(target))) as work:
            staged = os.path.join(work, "dataset")
            out.to_parquet(staged)
            datasets.replace_directory(staged, target)
    else:
        datasets.write(out.compute(), target)


def _is_url(path: str) -> bool:
    """Whether ``path`` names a file through fsspec (``s3://bucket/key``, ``file:///data/x``)."""
    protocol, sep, _ = str(path).partition("://")
    return bool(sep) and protocol.isidentifier()


#: Seconds to wait for a scheduler to answer: distributed's own timeout covers the connection, not
#: a peer that accepts it and then says nothing.
CONNECT_SECONDS = 20.0

#: Seconds a run waits on a cluster that has no worker (every one stopped, or none ever came) before
#: it gives up: a worker's nanny restarts it within a few seconds, a cluster without one waits for
#: ever. The scheduler is asked every ``WATCH_SECONDS``.
NO_WORKER_SECONDS = 30.0
WATCH_SECONDS = 1.0


class _Watch:
    """A thread that watches the cluster while a run waits on it: when the scheduler has had no
    worker for ``NO_WORKER_SECONDS``, or stops answering, it says why (``reason``) and closes the
    client, which ends the run's wait; ``failed`` then gives the run's error as one line."""

    def __init__(self, client: Any, where: str):
        self.client, self.where = client, where
        self.reason: str | None = None
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._watch, name="circlecut-watch", daemon=True)

    def __enter__(self) -> _Watch:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join(WATCH_SECONDS + CONNECT_SECONDS)

    def _watch(self) -> None:
        alone_since: float | None = None
        while not self._stop.wait(WATCH_SECONDS):
            try:
                workers = len(self.client.nthreads())
            except Exception:  # the scheduler is gone: the run's own wait fails too
                if not self._stop.is_set():
                    self._give_up("the Dask scheduler stopped answering")
                return
            now = time.monotonic()
            alone_since = None if workers else alone_since if alone_since is not None else now
            if alone_since is not None and now - alone_since >= NO_WORKER_SECONDS:
                self._give_up(
                    f"the Dask cluster has had no worker for {NO_WORKER_SECONDS:g} s (every one stopped, "
                    "or none joined): start workers, or run without --scheduler"
                )
                return

    def _give_up(self, reason: str) -> None:
        self.reason = reason
        with contextlib.suppress(Exception):
            self.client.close(timeout=WATCH_SECONDS)

    def failed(self, error: BaseException) -> InputError | None:
        """The run's error as one line, when the cluster is why it failed (None: another error,
        which is circlecut's own or a bug)."""
        if isinstance(error, InputError):
            return None
        if self.reason is None:
            from distributed.scheduler import KilledWorker

            # Distributed's own ways of failing a wait: a task cancelled or lost with its worker, a
            # worker killed by its task more than the scheduler allows, a connection gone.
            if not isinstance(error, (CancelledError, KilledWorker, OSError, TimeoutError)):
                return None
            try:
                workers = len(self.client.nthreads())
            except Exception:
                self.reason = "the Dask scheduler stopped answering"
            else:
                self.reason = (
                    "the Dask cluster lost the workers running the job"
                    if not workers or not isinstance(error, KilledWorker)
                    else f"a Dask worker died running the job ({_first_line(error)})"
                )
        return InputError(self.reason, source=self.where)


def _connect(distributed: Any, scheduler: str) -> Any:
    """A client of the scheduler at ``scheduler``, or an ``InputError`` within ``CONNECT_SECONDS``."""
    _check_address(scheduler)
    made: dict[str, Any] = {}

    def connect() -> None:
        try:
            made["client"] = distributed.Client(scheduler, timeout="10s")
        except BaseException as exc:  # handed to the caller's thread below
            made["error"] = exc

    # A daemon thread: if the peer never answers, the process still ends when the command does.
    thread = threading.Thread(target=connect, name="circlecut-connect", daemon=True)
    thread.start()
    thread.join(CONNECT_SECONDS)
    where = f"--scheduler {scheduler}"
    if thread.is_alive():
        raise InputError(
            f"cannot reach the Dask scheduler: no answer within {CONNECT_SECONDS:g} s (is it a Dask scheduler?)",
            source=where,
        )
    error = made.get("error")
    if isinstance(error, (OSError, TimeoutError, ValueError)):
        raise InputError(f"cannot reach the Dask scheduler: {_first_line(error)}", source=where) from None
    if error is not None:
        raise error
    return made["client"]


def _check_address(scheduler: str) -> None:
    """A TCP address a scheduler can have: ``tcp://host:port`` (or ``host:port``), port 1–65535."""
    protocol, _, rest = scheduler.rpartition("://")
    if protocol not in ("", "tcp"):
        raise InputError(f"circlecut connects over tcp:// (got {protocol}://)", source=f"--scheduler {scheduler}")
    host, _, port = rest.rpartition(":")
    if not host or not port.isdigit() or not 1 <= int(port) <= 65535:
        raise InputError("give tcp://HOST:PORT, a port from 1 to 65535", source=f"--scheduler {scheduler}")


def _partitions(client: Any) -> int:
    """Partitions for a dataset read on the driver: a few per worker."""
    return max(1, 4 * len(client.scheduler_info().get("workers", {}) or [1]))


def _first_line(error: BaseException) -> str:
    text = str(error).strip().splitlines()
    return text[0] if text else type(error).__name__


def _smooth_partition(frame: Any, chosen: Any, opts: Options, partition_info: Any = None) -> Any:
    """One partition smoothed on its worker, errors naming the partition."""
    number = partition_info["number"] if partition_info else 0
    values = np.asarray(frame.geometry.array, dtype=object)
    labels = [Where(index, number) for index in frame.index.tolist()]
    return _with_geometry(frame, shapely_integration._smooth_array(values, (chosen, opts), labels))


def _with_geometry(frame: Any, values: Any) -> Any:
    out = frame.copy()
    out[frame.geometry.name] = type(frame.geometry)(values, index=frame.index, crs=frame.crs)
    return out


#: Cells along the longer side of a partition's footprint: the grid that finds which partitions'
#: segments may meet.
GRID = 256

#: Buckets the vertex summaries are merged in, at most: one per partition up to this.
BUCKETS = 64


def _read(frame: Any, snap: float | None) -> tuple[Any, Any]:
    """The partition's curves as its border graph sees them (``bordergraph.graph_input``), and their
    footprint."""
    from .. import bordergraph

    curves, closed = shapely_integration._graph_input(np.asarray(frame.geometry.array, dtype=object))
    ragged, flags = bordergraph.graph_input(curves, closed, snap)
    made = (ragged.coords, ragged.offsets, flags)
    return made, _footprint(bordergraph.segments(ragged, flags))


def _cells(segments: np.ndarray, level: int) -> np.ndarray:
    """Each segment's box as the cells of side ``2**level`` it covers, ``(n, 4)``: first column and
    row, last column and row. Cells of a power of two nest and are found by an exact scaling, so two
    boxes that meet share a cell at any level."""
    low = np.minimum(segments[:, :2], segments[:, 2:])
    high = np.maximum(segments[:, :2], segments[:, 2:])
    return np.hstack([np.floor(np.ldexp(low, -level)), np.floor(np.ldexp(high, -level))])


def _footprint(segments: np.ndarray) -> tuple[int, np.ndarray, np.ndarray] | None:
    """The cells the partition's segments cover, at the level where its box is about ``GRID`` cells
    across: the level, the first cell, and a table of sums (the covered cells in any rectangle are four
    lookups). None for a partition without a finite segment."""
    segments = _finite(segments)
    if not len(segments):
        return None
    span = float(np.max(segments.max(axis=0) - segments.min(axis=0)))
    level = int(np.ceil(np.log2(span / GRID))) if span > 0 else 0
    cells = _cells(segments, level)
    first = cells[:, :2].min(axis=0)
    x0, y0, x1, y1 = (cells - np.tile(first, 2)).astype(np.int64).T
    width, height = int(x1.max()) + 1, int(y1.max()) + 1
    # Each box's four corners marked +1/-1 (counted in one pass: np.add.at is slow), summed up.
    size = (height + 1) * (width + 1)
    counts = np.zeros(size, dtype=np.int64)
    for dx, dy, sign in ((x0, y0, 1), (x1 + 1, y0, -1), (x0, y1 + 1, -1), (x1 + 1, y1 + 1, 1)):
        counts += sign * np.bincount(dy * (width + 1) + dx, minlength=size)
    marks = counts.reshape(height + 1, width + 1)
    covered = (marks.cumsum(axis=0).cumsum(axis=1)[:height, :width] > 0).astype(np.int64)
    table = np.zeros((height + 1, width + 1), dtype=np.int64)
    table[1:, 1:] = covered.cumsum(axis=0).cumsum(axis=1)
    return level, first, table


def _near(curves: tuple[Any, ...], footprints: list[Any], number: int) -> tuple[np.ndarray, ...]:
    """Partition ``number``'s segments whose boxes lie in cells each other partition covers (none
    for itself)."""
    from .. import bordergraph
    from ..ragged import Ragged

    coords, offsets, closed = curves
    segments = _finite(bordergraph.segments(Ragged(coords, offsets), closed))
    low = np.minimum(segments[:, :2], segments[:, 2:])
    high = np.maximum(segments[:, :2], segments[:, 2:])
    box = (low.min(axis=0), high.max(axis=0)) if len(segments) else None
    out = []
    for p, footprint in enumerate(footprints):
        if p == number or footprint is None or box is None:
            out.append(np.zeros((0, 4)))
            continue
        level, first, table = footprint
        height, width = table.shape[0] - 1, table.shape[1] - 1
        # The boxes that reach the footprint's box at all, then the cells they cover; a partition
        # whose box misses it (most of them, in a large map) is passed over without a look at its
        # segments.
        scale = np.ldexp(1.0, level)
        start, stop = first * scale, (first + [width, height]) * scale
        if (box[1] < start).any() or (box[0] >= stop).any():
            out.append(np.zeros((0, 4)))
            continue
        reach = (high[:, 0] >= start[0]) & (high[:, 1] >= start[1]) & (low[:, 0] < stop[0]) & (low[:, 1] < stop[1])
        cells = _cells(segments[reach], level) - np.tile(first, 2)
        x0, y0 = (np.clip(cells[:, k], 0, n - 1).astype(np.int64) for k, n in ((0, width), (1, height)))
        x1, y1 = (np.clip(cells[:, k], 0, n - 1).astype(np.int64) for k, n in ((2, width), (3, height)))
        hits = table[y1 + 1, x1 + 1] - table[y0, x1 + 1] - table[y1 + 1, x0] + table[y0, x0]
        out.append(np.ascontiguousarray(segments[reach][hits > 0]))
    return tuple(out)


def _finite(segments: np.ndarray) -> np.ndarray:
    """The segments whose four numbers are finite (all of them, without a copy, as usual)."""
    if np.isfinite(segments).all():
        return segments
    kept: np.ndarray = segments[np.isfinite(segments).all(axis=1)]
    return kept


def _any(flags: list[bool]) -> bool:
    return any(flags)


def _summary(curves: tuple[Any, ...], near: list[np.ndarray], buckets: int, number: int) -> tuple[Any, ...]:
    """What partition ``number`` says of its vertices, noded where the others' ``near`` segments
    meet them, in ``buckets`` parts by a hash of each vertex; and last, whether it has a vertex
    twice or one that ends a nearby segment. The summary is made noded: when no partition has a
    shared vertex, nothing is kept shared and the summaries go unused."""
    from .. import bordergraph
    from ..ragged import Ragged

    coords, offsets, closed = (np.require(a, requirements=["C", "A"]) for a in curves)
    ragged, nearby = Ragged(coords, offsets), _stacked(near)
    found = bordergraph.summary(ragged, closed, nearby, True)
    if found is None:  # a point that is not finite: the partition's smoothing names it
        found = (np.zeros((0, 2)), np.zeros(0, dtype=bool), np.zeros((0, 4)), np.zeros(0, dtype=np.int64))
    # Split by bucket in one stable sort (a mask per bucket would pass over every vertex each time).
    bucket = _bucket(found[0], buckets)
    order = np.argsort(bucket, kind="stable")
    cuts = np.searchsorted(bucket[order], np.arange(1, buckets))
    parts = [np.split(a[order], cuts) for a in found]
    pieces = tuple(tuple(np.ascontiguousarray(part[b]) for part in parts) for b in range(buckets))
    return (*pieces, bordergraph.shares_a_vertex(ragged, nearby))


def _stacked(pieces: list[Any], width: int = 4) -> np.ndarray:
    """Arrays that came from other partitions, one after the other, aligned for the core."""
    return np.ascontiguousarray(np.concatenate([np.asarray(p, dtype=np.float64).reshape(-1, width) for p in pieces]))


def _bucket(keys: np.ndarray, buckets: int) -> np.ndarray:
    """Each vertex's bucket, from its coordinates' bits (the same on every machine)."""
    bits = np.ascontiguousarray(keys, dtype=np.float64).view(np.uint64).reshape(-1, 2)
    mix = np.uint64(0x9E3779B97F4A7C15)
    spread: np.ndarray = ((bits[:, 0] * mix) ^ bits[:, 1]) * mix
    return np.asarray((spread >> np.uint64(32)) % np.uint64(buckets), dtype=np.int64)


def _merged(pieces: list[Any]) -> tuple[Any, ...]:
    """One bucket of every partition's summary merged: what each partition must know of it, and
    whether any vertex in it is run through more than once in the whole map."""
    summaries = [tuple(np.require(a, requirements=["C", "A"]) for a in piece) for piece in pieces]
    known = _native.merge_summaries(summaries)
    shares = any(len(shared) for _, shared in known) or any(bool((piece[3] > 1).any()) for piece in summaries)
    return (*known, shares)


def _smooth_knowing(
    frame: Any,
    chosen: Any,
    opts: Options,
    known: list[Any],
    shares: list[bool],
    near: list[np.ndarray],
    noded: bool,
    number: int,
) -> Any:
    """Partition ``number`` smoothed where it lies, knowing what the other partitions say of its
    vertices (one piece per bucket) and their segments near it."""
    from ..bordergraph import Known

    junctions, shared = (_stacked([piece[k] for piece in known], 2) for k in (0, 1))
    # Without a vertex in common anywhere, nothing is kept shared (the summaries were made noded).
    told = Known(junctions, shared, noded and any(shares), _stacked(near), noded)
    values = np.asarray(frame.geometry.array, dtype=object)
    labels = [Where(index, number) for index in frame.index.tolist()]
    return _with_geometry(frame, shapely_integration._smooth_array(values, (chosen, opts), labels, told))


__all__ = ["Where", "smooth", "smooth_file"]
