"""The functional API: ``subdivide`` (one polygon), ``subdivide_many`` (ragged arrays of many) and
``smooth_curves`` (the ``Curve`` objects of a document), all through the one smoothing path
(``circlecut.pipeline``) with one ``Options`` object."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Literal, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import bordergraph
from ._checks import as_flag, as_points
from .arcs import ArcSpline, limit
from .document import Curve
from .errors import BadOffsetsError, BufferLengthError, InputError, relabel
from .options import Options
from .pipeline import Progress, Report, smooth_arrays
from .ragged import Ragged
from .subdivision import NonlinearScheme, Scheme, resolve_scheme

SchemeLike = str | Scheme | NonlinearScheme


@overload
def subdivide(
    points: ArrayLike,
    scheme: SchemeLike = ...,
    levels: int | None = ...,
    closed: bool = ...,
    *,
    options: Options | None = ...,
    arcs: Literal[False] = ...,
    out: NDArray[np.float64] | None = ...,
    **settings: Any,
) -> NDArray[np.float64]: ...


@overload
def subdivide(
    points: ArrayLike,
    scheme: SchemeLike = ...,
    levels: int | None = ...,
    closed: bool = ...,
    *,
    options: Options | None = ...,
    arcs: Literal[True],
    out: None = ...,
    **settings: Any,
) -> ArcSpline: ...


def subdivide(
    points: ArrayLike,
    scheme: SchemeLike = "lian4",
    levels: int | None = None,
    closed: bool = True,
    *,
    options: Options | None = None,
    arcs: bool = False,
    out: NDArray[np.float64] | None = None,
    **settings: Any,
) -> NDArray[np.float64] | ArcSpline:
    """Subdivide one polygon or polyline.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        The control polygon: real, finite coordinates.
    scheme : str or Scheme or NonlinearScheme, default "lian4"
        A name from ``schemes()`` or a scheme object.
    levels : int, optional
        Levels of subdivision (1 when neither ``tolerance`` nor ``max_segment`` chooses them).
    closed : bool, default True
        A closed polygon, or an open polyline.
    options : Options, optional
        Settings to start from; keywords in ``settings`` change them.
    arcs : bool, default False
        With a ``tolerance``: the limit curve as an ``ArcSpline`` within it, instead of points.
    out : ndarray, optional
        A writeable, C-contiguous ``(N, 2)`` float64 array of exactly the result's rows
        (``Scheme.level_sizes`` tells them in advance) that receives the result. With fixed levels
        and no corners the core writes straight into it; otherwise the result is copied there.
    **settings
        Any field of ``Options`` (``tolerance``, ``max_segment``, ``keep_ends``, ``keep_corners``,
        ``corners``, ``max_points``, ``threads``) and the scheme's parameters (``kappa`` and ``eps``
        for lian4, ``w`` for dlg4, lian3 and lian3b).

    Returns
    -------
    ndarray or ArcSpline
        The ``(N, 2)`` float64 curve (``out`` itself when given), or the ``ArcSpline`` with
        ``arcs=True``.

    Raises
    ------
    InputError
        A subclass naming the problem: bad points (``NonFiniteError``, ``TooFewPointsError``), an
        unknown scheme or parameter, a value out of range, an output over the point budget
        (``TooManyPointsError``), an ``out`` of the wrong length (``BufferLengthError``).

    Examples
    --------
    >>> import circlecut
    >>> circlecut.subdivide([[1, 1], [-1, 1], [-1, -1], [1, -1]], "lian4", levels=3).shape
    (32, 2)
    >>> circlecut.subdivide([[0, 0], [2, 0], [2, 2]], "chaikin", 1, closed=False, corners=[1]).tolist()
    [[0.0, 0.0], [0.5, 0.0], [1.5, 0.0], [2.0, 0.0], [2.0, 0.5], [2.0, 1.5], [2.0, 2.0]]

    Into a buffer of the caller's, sized by the scheme:

    >>> import numpy as np
    >>> square = [[1, 1], [-1, 1], [-1, -1], [1, -1]]
    >>> buffer = np.empty((circlecut.scheme("lian4").level_sizes(4, 3)[-1], 2))
    >>> circlecut.subdivide(square, "lian4", 3, out=buffer) is buffer
    True
    """
    chosen, opts = resolve_scheme(scheme, levels, options, settings)
    is_closed = as_flag("closed", closed)
    if arcs:
        if out is not None:
            raise InputError("out= takes points: with arcs=True the result is an ArcSpline")
        return limit(chosen, as_points(points), is_closed, opts)
    if out is not None:
        return _into(out, chosen, as_points(points), is_closed, opts)
    coords, _ = smooth_arrays(chosen, [as_points(points)], np.array([is_closed]), opts, single=True)
    return coords


def _into(
    out: Any, chosen: Scheme | NonlinearScheme, points: NDArray[np.float64], closed: bool, opts: Options
) -> NDArray[np.float64]:
    """``subdivide`` into the caller's ``out``: by the core itself where one native call makes the
    curve (a native scheme, fixed levels, no corners), else the result copied in."""
    if not isinstance(out, np.ndarray) or out.dtype != np.float64 or out.ndim != 2:
        array = isinstance(out, np.ndarray)
        kind = f"an array of dtype {out.dtype}, shape {out.shape}" if array else type(out).__name__
        raise InputError(f"out must be a float64 array of shape (n, 2), got {kind}")
    direct = not opts.by_accuracy and opts.corners is None and opts.keep_corners is None
    if direct and isinstance(chosen, Scheme):
        return chosen._core.subdivide(points, opts.level_count, closed, opts.request(), None, out)
    coords, _ = smooth_arrays(chosen, [points], np.array([closed]), opts, single=True)
    if out.shape != coords.shape:
        raise BufferLengthError(f"the output buffer holds {out.shape[0]} points, the result has {len(coords)}")
    if not out.flags.writeable:
        raise InputError("out must be a writeable array")
    out[...] = coords
    return out


def subdivide_many(
    coords: Any,
    offsets: ArrayLike | None = None,
    scheme: SchemeLike = "lian4",
    levels: int | None = None,
    closed: Any = True,
    *,
    options: Options | None = None,
    **settings: Any,
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Subdivide many curves in one call.

    Parameters
    ----------
    coords : array_like, shape (N, 2), or list of array_like
        The curves one after another (curve ``i`` is ``coords[offsets[i]:offsets[i + 1]]``), or a
        list of ``(n_i, 2)`` arrays with ``offsets`` left out.
    offsets : array_like of int, optional
        ``m + 1`` whole numbers from 0 to ``N`` that cut ``coords`` into ``m`` curves.
    scheme : str or Scheme or NonlinearScheme, default "lian4"
        A name from ``schemes()`` or a scheme object.
    levels : int, optional
        Levels of subdivision, as for ``subdivide``.
    closed : bool or array_like of bool, default True
        One flag for every curve, or one per curve.
    options : Options, optional
        Settings to start from; keywords in ``settings`` change them.
    **settings
        The settings of ``subdivide``, applied curve by curve.

    Returns
    -------
    coords : ndarray, shape (M, 2)
        The results one after another.
    offsets : ndarray of int64, shape (m + 1,)
        Where each result starts, and the end.

    Raises
    ------
    InputError
        As ``subdivide``; a bad curve is named by its index (``error.curve``), bad offsets by theirs
        (``BadOffsetsError``). The point budget holds for the whole output.

    Examples
    --------
    >>> import circlecut
    >>> out, offsets = circlecut.subdivide_many([[[0, 0], [2, 0], [1, 2]], [[0, 0], [1, 1]]], None, "chaikin", 2,
    ...                                         closed=[True, False])
    >>> offsets.tolist()
    [0, 12, 20]
    """
    chosen, opts = resolve_scheme(scheme, levels, options, settings)
    if _one_call(chosen, opts, coords, offsets, closed):
        # No corners: the whole ragged array in one native request, which checks it in one pass, chooses
        # every curve's level and names a bad curve by its index; nothing per curve in Python.
        points = np.require(coords, np.float64, ["C", "A"])
        cuts = np.require(offsets, np.int64, ["C", "A"])
        flags = np.require(np.atleast_1d(closed), np.bool_, ["C", "A"])
        out, out_offsets, _, _, _ = chosen._smooth(points, cuts, flags, opts.request())
        return out, out_offsets
    curves = _curves(coords, offsets)
    flags = np.asarray(closed)
    if flags.dtype != np.bool_ or flags.ndim > 1:
        raise InputError(f"closed must be a bool or a 1-d array of bools, got {closed!r}"[:120])
    flags = flags.reshape(-1)
    if len(flags) not in (1, len(curves)):
        raise BadOffsetsError(
            f"offsets[0]: closed has {len(flags)} entries for {len(curves)} curves (give one, or one per curve)",
            index=0,
        )
    return smooth_arrays(chosen, curves, np.broadcast_to(flags, len(curves)), opts)


def _one_call(chosen: Any, opts: Options, coords: Any, offsets: Any, closed: Any) -> bool:
    """Whether ``subdivide_many`` can hand the ragged array to the core as it is."""
    return (
        isinstance(chosen, Scheme)
        and opts.corners is None
        and opts.keep_corners is None
        and isinstance(coords, np.ndarray)
        and coords.dtype == np.float64
        and coords.ndim == 2
        and coords.shape[1:] == (2,)
        and isinstance(offsets, np.ndarray)
        and offsets.dtype == np.int64
        and offsets.ndim == 1
        and np.asarray(closed).dtype == np.bool_
        and np.ndim(closed) <= 1
    )


def _curves(coords: Any, offsets: ArrayLike | None) -> list[NDArray[np.float64]]:
    """The curves of a ragged array (or of a list of arrays), checked as the core checks them."""
    if offsets is None:
        if not isinstance(coords, (list, tuple)):
            raise InputError("without offsets, coords must be a list of (n, 2) arrays")
        return [as_points(c, f"curve {i}") for i, c in enumerate(coords)]
    points = as_points(coords, "coords")
    cuts = np.asarray(offsets)
    if cuts.ndim != 1 or cuts.dtype.kind not in "iu":
        raise BadOffsetsError(
            f"offsets must be a 1-d array of whole numbers, got shape {cuts.shape}, dtype {cuts.dtype}", index=0
        )
    negative = np.flatnonzero(cuts < 0)
    if negative.size:
        i = int(negative[0])
        raise BadOffsetsError(f"offsets[{i}]: {cuts[i]} is negative", index=i)
    if len(cuts) == 0 or cuts[0] != 0:
        raise BadOffsetsError("offsets[0]: the first offset must be 0", index=0)
    if cuts[-1] != len(points):
        raise BadOffsetsError(
            f"offsets[{len(cuts) - 1}]: the last offset must be {len(points)} (the number of points), got {cuts[-1]}",
            index=len(cuts) - 1,
        )
    falls = np.flatnonzero(np.diff(cuts) < 0)
    if falls.size:
        i = int(falls[0]) + 1
        raise BadOffsetsError(f"offsets[{i}]: offsets must not decrease, got {cuts[i]} after {cuts[i - 1]}", index=i)
    return [points[cuts[i] : cuts[i + 1]] for i in range(len(cuts) - 1)]


def smooth_collection(
    chosen: Scheme | NonlinearScheme,
    curves: Sequence[NDArray[np.float64]],
    closed: Sequence[bool] | NDArray[np.bool_],
    options: Options,
    *,
    labels: Sequence[str | None] | None = None,
    groups: Sequence[int] | NDArray[np.int64] | None = None,
    progress: Progress | None = None,
    report: Report | None = None,
    shared: bool = True,
    known: bordergraph.Known | None = None,
) -> Sequence[NDArray[np.float64]]:
    """The curves of one collection (a document, a GeoDataFrame) smoothed together: when ``shared``
    (a map, whose borders are shared) and ``options.topology``, every border two or more of them
    share is smoothed once (``bordergraph``; ``known``: the collection is one part of a map, and this is
    what the other parts say);
    geometry that smoothing would make invalid is handled as ``options.on_invalid`` says (default
    ``reduce``). ``groups`` says which curves make one geometry (they may not cross one another)."""
    flags = np.asarray(closed, dtype=bool).reshape(-1)
    own = np.arange(len(curves), dtype=np.int64) if groups is None else np.asarray(groups, dtype=np.int64)
    on_invalid = options.on_invalid or "reduce"
    found = bordergraph.shared_graph(curves, flags, shared and options.topology, options.snap, known)
    if found is not None:
        graph, seen = found
        return _smooth_borders(chosen, graph, seen, flags, options, labels, own, on_invalid, progress, report)
    coords, offsets = smooth_arrays(
        chosen,
        curves,
        flags,
        options,
        labels=labels,
        groups=own,
        on_invalid=on_invalid,
        progress=progress,
        report=report,
    )
    return Ragged(coords, offsets)


def _smooth_borders(
    chosen: Scheme | NonlinearScheme,
    graph: bordergraph.BorderGraph,
    curves: Ragged,
    flags: NDArray[np.bool_],
    options: Options,
    labels: Sequence[str | None] | None,
    groups: NDArray[np.int64],
    on_invalid: str,
    progress: Progress | None,
    report: Report | None,
) -> Sequence[NDArray[np.float64]]:
    """The borders of the graph smoothed once each (open ones keep their end nodes), the curves rebuilt
    from them; curves outside the graph smoothed alone."""

    def name(i: int) -> str:
        return (labels[i] if labels is not None else None) or f"curve {i}"

    corners = bordergraph.corner_positions(graph, curves, options.corners) if options.corners is not None else None
    border_options = (
        options.with_(keep_ends=True, corners=None) if corners is not None else options.with_(keep_ends=True)
    )
    coords, offsets = smooth_arrays(
        chosen,
        graph.borders,
        graph.closed,
        border_options,
        labels=_BorderNames(graph.first_users(), name),
        groups=[0] * len(graph.borders),
        corners=corners,
        on_invalid=on_invalid,
        progress=progress,
        report=report,
    )
    rebuilt, outside = graph.rebuilt(Ragged(coords, offsets), flags)
    alone = np.flatnonzero(outside).tolist()
    if not alone:
        return rebuilt
    out: list[NDArray[np.float64]] = list(rebuilt)
    coords, offsets = smooth_arrays(
        chosen,
        [curves[i] for i in alone],
        flags[alone],
        options,
        labels=[name(i) for i in alone],
        groups=[groups[i] for i in alone],
        on_invalid=on_invalid,
        report=report,
    )
    for k, i in enumerate(alone):
        out[i] = coords[offsets[k] : offsets[k + 1]]
    return out


class _BorderNames(Sequence[str]):
    """Each border's name in errors and reports, made when asked for: its first curve's, and the
    border (``feature 3: Polygon ring 0 (border 17)``)."""

    def __init__(self, first_users: NDArray[np.int64], name: Callable[[int], str]):
        self._first, self._name = first_users, name

    def __len__(self) -> int:
        return len(self._first)

    def __getitem__(self, border: int) -> str:  # type: ignore[override]
        return f"{self._name(int(self._first[border]))} (border {border})"


def smooth_curves(
    curves: Sequence[Curve],
    scheme: SchemeLike = "lian4",
    levels: int | None = None,
    *,
    options: Options | None = None,
    progress: Progress | None = None,
    report: Report | None = None,
    shared: bool = False,
    **settings: Any,
) -> None:
    """Smooth a document's ``Curve`` objects in place, as one collection.

    Parameters
    ----------
    curves : sequence of Curve
        The curves of a document (``circlecut.document.Curve``); each gets its new points.
    scheme : str or Scheme or NonlinearScheme, default "lian4"
        A name from ``schemes()`` or a scheme object.
    levels : int, optional
        Levels of subdivision, as for ``subdivide``.
    options : Options, optional
        Settings to start from; keywords in ``settings`` change them.
    progress : callable, optional
        ``progress(done, total)``, called as the work goes.
    report : Report, optional
        Learns which curves were held back to keep the geometry valid.
    shared : bool, default False
        Borders the curves share are smoothed once, as in a map.
    **settings
        The settings of ``subdivide``.

    Returns
    -------
    None
        The curves are changed in place.

    Raises
    ------
    InputError
        As ``subdivide``, naming a curve by its ``where`` label.

    Examples
    --------
    >>> import circlecut
    >>> from circlecut.document import Curve
    >>> curves = [Curve([[0, 0], [4, 0], [0, 3]], closed=True)]
    >>> circlecut.smooth_curves(curves, "chaikin", 2)
    >>> curves[0].points.shape
    (12, 2)
    """
    chosen, opts = resolve_scheme(scheme, levels, options, settings)
    arrays = []
    for i, curve in enumerate(curves):
        try:
            arrays.append(as_points(curve.points))
        except InputError as exc:
            raise relabel(exc, curve.where, i) from None
    groups = [curve.group if curve.group is not None else -1 - i for i, curve in enumerate(curves)]
    results = smooth_collection(
        chosen,
        arrays,
        [bool(c.closed) for c in curves],
        opts,
        labels=[c.where for c in curves],
        groups=groups,
        progress=progress,
        report=report,
        shared=shared,
    )
    for curve, points in zip(curves, results):
        curve.points = points
