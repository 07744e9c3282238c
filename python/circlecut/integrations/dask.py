"""Dask (optional extra ``circlecut[dask]``): a dask-geopandas GeoDataFrame smoothed by a cluster,
with the same result, bit for bit, as ``integrations.shapely.smooth`` gives on one machine.

- With ``topology`` off, every partition is smoothed where it lies (``map_partitions``), through the
  batch API; nothing but the result leaves the workers.
- With ``topology`` on (the default), borders may be shared across partitions, so the driver
  gathers the geometry column, builds the border graph of the whole dataset once (``bordergraph``) and
  sends the arcs, which are independent, to the workers in shares of about ``TASK_POINTS`` points;
  validity and the rings are settled on the driver, and each partition gets its smoothed geometry
  back. The driver's memory bounds it: every vertex of the dataset, with the graph, is held there.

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

from ..errors import InputError, MissingDependencyError, relabel
from ..options import Options
from ..pipeline import computing_with
from ..subdivision import resolve_scheme
from . import shapely as shapely_integration

#: Input points per task sent to a worker: big enough that a task's work outweighs its sending.
TASK_POINTS = 1 << 20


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

    Lazy with topology off. With it on, the smoothing is done here (the driver gathers the
    geometry) and the result's partitions only put it back in place.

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
    lengths = [int(n) for n in ddf.map_partitions(len).compute()]
    geometry = ddf.geometry.compute()
    partition_of = np.repeat(np.arange(len(lengths)), lengths)
    labels = [Where(index, int(p)) for index, p in zip(geometry.index.tolist(), partition_of)]
    client = _client()
    with computing_with(_Cluster(dask, client)):
        values = shapely_integration._smooth_array(np.asarray(geometry.array, dtype=object), (chosen, opts), labels)
    starts = np.concatenate([[0], np.cumsum(lengths)]).astype(int)
    pieces = [values[starts[p] : starts[p + 1]] for p in range(len(lengths))]
    # On a cluster the smoothed pieces go to the workers once, ahead of the graph, not inside it.
    held = client.scatter(pieces) if client is not None else pieces
    parts = [dask.delayed(_with_geometry)(part, held[p]) for p, part in enumerate(ddf.to_delayed())]
    import dask.dataframe  # the submodule, beside dask itself

    return dask.dataframe.from_delayed(parts, meta=ddf._meta, divisions=ddf.divisions)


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
        The dataset to read (GeoParquet, GeoPackage, FlatGeobuf, Shapefile).
    target : str
        Where to write; a GeoParquet target becomes a folder of part files.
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
    if not os.path.exists(source):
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
    if datasets.kind(target) == "parquet":
        with staging_folder(os.path.dirname(os.path.abspath(target))) as work:
            staged = os.path.join(work, "dataset")
            out.to_parquet(staged)
            datasets.replace_directory(staged, target)
    else:
        datasets.write(out.compute(), target)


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


def _client() -> Any:
    """The active ``distributed.Client``, if any."""
    try:
        import distributed

        return distributed.get_client()
    except (ImportError, ValueError):
        return None


class _Cluster:
    """The pipeline's engine: a batch of jobs in shares of about ``TASK_POINTS`` points, one task
    each, made as ``chosen._smooth`` makes them, in the order of the jobs; on a distributed cluster
    each share is sent to the workers as data, not inside the task graph."""

    def __init__(self, dask: Any, client: Any = None):
        self.dask, self.client = dask, client

    def __call__(
        self,
        chosen: Any,
        coords: np.ndarray,
        offsets: np.ndarray,
        closed: np.ndarray,
        request: Any,
        ceilings: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
        # Shares of consecutive jobs, each closed once it holds TASK_POINTS input points.
        sizes = np.cumsum(np.diff(offsets))
        cuts = [0]
        while cuts[-1] < len(sizes):
            before = int(sizes[cuts[-1] - 1]) if cuts[-1] else 0
            cuts.append(min(int(np.searchsorted(sizes, before + TASK_POINTS, side="left")) + 1, len(sizes)))
        work = [
            (
                np.ascontiguousarray(coords[offsets[a] : offsets[b]]),
                np.ascontiguousarray(offsets[a : b + 1] - offsets[a]),
                np.ascontiguousarray(closed[a:b]),
                np.ascontiguousarray(ceilings[a:b]),
            )
            for a, b in zip(cuts[:-1], cuts[1:])
        ]
        if self.client is not None:
            sent = self.client.scatter(work)
            futures = [self.client.submit(_share, chosen, data, request, a) for data, a in zip(sent, cuts)]
            done = self.client.gather(futures)
        else:
            done = self.dask.compute(
                *[self.dask.delayed(_share)(chosen, data, request, a) for data, a in zip(work, cuts)]
            )
        if not done:
            return np.zeros((0, 2)), np.zeros(1, dtype=np.int64), np.zeros(0, np.int64), np.zeros(0), 0
        starts = np.cumsum([0] + [len(share[0]) for share in done])
        out_offsets = np.concatenate([[0]] + [share[1][1:] + at for share, at in zip(done, starts)])
        return (
            np.concatenate([share[0] for share in done]),
            out_offsets.astype(np.int64),
            np.concatenate([share[2] for share in done]),
            np.concatenate([share[3] for share in done]),
            sum(int(share[4]) for share in done),
        )


def _share(chosen: Any, work: tuple[np.ndarray, ...], request: Any, first: int) -> tuple[Any, ...]:
    """A share of the jobs, on a worker, which chooses their levels itself; an error names the job by
    its place among all of them."""
    # Arrays that crossed a process boundary may come unaligned within the message that carried them.
    coords, offsets, closed, ceilings = (np.require(a, requirements=["C", "A"]) for a in work)
    try:
        return tuple(chosen._smooth(coords, offsets, closed, request, ceilings))
    except InputError as exc:
        raise relabel(exc, None, first + (exc.curve if exc.curve is not None else 0)) from None


__all__ = ["TASK_POINTS", "Where", "smooth", "smooth_file"]
