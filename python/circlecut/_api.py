"""The functional API: ``subdivide``, ``scheme``, ``schemes``."""

from __future__ import annotations

import numpy as np

from . import _native
from ._checks import as_count, as_points
from ._corners import corner_indices, is_still, join, pieces
from ._levels import by_accuracy
from ._native import InputError
from ._scheme import DEFAULT_MAX_POINTS, NonlinearScheme, Scheme


def scheme(name: str, **params) -> Scheme:
    """The built-in scheme ``name`` (see ``schemes()``) with these parameters changed.

    >>> import circlecut
    >>> circlecut.scheme("lian4", kappa=0.9)
    Scheme('lian4', kappa=0.9, eps=1e-12)
    """
    if not isinstance(name, str):
        raise InputError(f"scheme name must be a string, got {name!r}")
    return Scheme(_native.Scheme.named(name)).with_params(**params)


def schemes() -> list[dict]:
    """The registry: per built-in scheme its name, summary, arity, linear, interpolating, the circle it
    preserves ('incircle', 'circumcircle' or 'none'), the seed equations and its parameters."""
    return _native.registry()


def _resolve(chosen, params: dict) -> Scheme | NonlinearScheme:
    """A scheme object from a name or an object, with ``params`` applied."""
    if isinstance(chosen, str):
        return scheme(chosen, **params)
    if isinstance(chosen, (Scheme, NonlinearScheme)):
        return chosen.with_params(**params) if params else chosen
    raise InputError(f"scheme must be a name or a scheme object, got {chosen!r}")


def subdivide(points, scheme: str | Scheme | NonlinearScheme = "lian4", levels: int | None = None,
              closed: bool = True, *, keep_ends: bool = True, max_points: int = DEFAULT_MAX_POINTS,
              threads: int | None = None, tolerance: float | None = None, max_segment: float | None = None,
              keep_corners: float | None = None, corners=None, **params) -> np.ndarray:
    """Subdivide a polygon ``levels`` times; returns an ``(N, 2)`` float64 array.

    ``points`` is any ``(n, 2)`` array-like of real numbers; ``scheme`` a name or a scheme object,
    ``params`` its parameters (``kappa``, ``eps`` for lian4, ``w`` for dlg4/lian3/lian3b). Open
    polygons (``closed=False``) keep their end points unless ``keep_ends=False``. Bad input raises
    ``circlecut.InputError`` naming the problem; so does an output over ``max_points`` points.
    ``threads`` caps the threads of large levels (default: every core; the result is the same).

    Instead of ``levels`` (default 1), ``tolerance=T`` takes the fewest levels whose curve is within T
    of the next level's (an upper bound of their Hausdorff distance, from the canonical order), and
    ``max_segment=S`` levels until no edge is longer than S; both together satisfy both.

    ``keep_corners=DEGREES`` keeps every vertex that turns by at least that angle sharp, and
    ``corners=[i, ...]`` names such vertices: the curve is cut there into open pieces that keep their
    ends, each piece is smoothed, and they are joined (a closed curve then starts at its first corner).

    >>> import circlecut
    >>> circlecut.subdivide([[1, 1], [-1, 1], [-1, -1], [1, -1]], "lian4", levels=3).shape
    (32, 2)
    >>> circlecut.subdivide([[0, 0], [2, 0], [2, 2]], "chaikin", 1, closed=False, corners=[1]).tolist()
    [[0.0, 0.0], [0.5, 0.0], [1.5, 0.0], [2.0, 0.0], [2.0, 0.5], [2.0, 1.5], [2.0, 2.0]]
    """
    chosen = _resolve(scheme, params)
    accuracy = tolerance is not None or max_segment is not None
    if accuracy and levels is not None:
        raise InputError("give levels, or tolerance/max_segment to choose them, not both")
    if keep_corners is not None or corners is not None:
        points = as_points(points)
        coords, _ = _smooth_curves([points], np.array([bool(closed)]), chosen, levels, keep_ends=bool(keep_ends),
                                   max_points=as_count("max_points", max_points), threads=threads,
                                   tolerance=tolerance, max_segment=max_segment, keep_corners=keep_corners,
                                   corners=[corners], single=True)
        return coords
    if accuracy:
        return by_accuracy(chosen, as_points(points), bool(closed), bool(keep_ends), as_count("max_points", max_points),
                           tolerance, max_segment)
    return chosen.subdivide(points, 1 if levels is None else levels, closed=closed, keep_ends=keep_ends,
                            max_points=max_points, threads=threads)


def subdivide_many(coords, offsets=None, scheme: str | Scheme | NonlinearScheme = "lian4", levels: int | None = None,
                   closed=True, *, keep_ends: bool = True, max_points: int = DEFAULT_MAX_POINTS,
                   threads: int | None = None, tolerance: float | None = None, max_segment: float | None = None,
                   keep_corners: float | None = None, **params) -> tuple[np.ndarray, np.ndarray]:
    """Subdivide many curves in one native call; returns ``(coords, offsets)`` of the results.

    The curves are ragged arrays: ``coords`` ``(N, 2)`` holds them one after another and curve ``i``
    is ``coords[offsets[i]:offsets[i + 1]]`` (``offsets`` has ``m + 1`` entries, from 0 to ``N``);
    or ``coords`` is a list of ``(n_i, 2)`` arrays and ``offsets`` is left out. ``closed`` is one bool
    or one per curve. A bad curve raises ``InputError`` naming its index. ``levels`` (default 1),
    ``tolerance``, ``max_segment`` and ``keep_corners`` mean what they mean for ``subdivide``, curve
    by curve; with corners, the pieces of every curve still go to the core in one call.

    >>> import circlecut
    >>> out, offsets = circlecut.subdivide_many([[[0, 0], [2, 0], [1, 2]], [[0, 0], [1, 1]]], None, "chaikin", 2,
    ...                                         closed=[True, False])
    >>> offsets.tolist()
    [0, 12, 20]
    """
    if offsets is None:
        if not isinstance(coords, (list, tuple)):
            raise InputError("without offsets, coords must be a list of (n, 2) arrays")
        curves = [as_points(c, f"curve {i}") for i, c in enumerate(coords)]
        offsets = np.concatenate([[0], np.cumsum([len(c) for c in curves])]).astype(np.int64)
        coords = np.concatenate(curves) if curves else np.zeros((0, 2))
    else:
        coords = as_points(coords, "coords")
        offsets = np.asarray(offsets)
        if offsets.ndim != 1 or offsets.dtype.kind not in "iu":
            raise InputError(f"offsets must be a 1-d array of whole numbers, got shape {offsets.shape}, dtype {offsets.dtype}")
        offsets = np.ascontiguousarray(offsets, dtype=np.int64)
    flags = np.asarray(closed)
    if flags.dtype != np.bool_ or flags.ndim > 1:
        raise InputError(f"closed must be a bool or a 1-d array of bools, got {closed!r}"[:120])
    flags = np.ascontiguousarray(flags.reshape(-1))
    chosen = _resolve(scheme, params)
    max_points = as_count("max_points", max_points)
    if tolerance is not None or max_segment is not None or keep_corners is not None:
        if tolerance is not None or max_segment is not None:
            if levels is not None:
                raise InputError("give levels, or tolerance/max_segment to choose them, not both")
        curves = _split_ragged(coords, offsets, flags)
        flags = np.broadcast_to(flags, len(curves)) if len(flags) == 1 else flags
        return _smooth_curves(curves, flags, chosen, levels, keep_ends=bool(keep_ends), max_points=max_points,
                              threads=threads, tolerance=tolerance, max_segment=max_segment,
                              keep_corners=keep_corners, corners=None)
    return _batch(coords, offsets, flags, chosen, 1 if levels is None else as_count("levels", levels),
                  bool(keep_ends), max_points, threads)


def _split_ragged(coords, offsets, flags) -> list[np.ndarray]:
    """The curves of a ragged array, checked as the core checks them."""
    if len(offsets) == 0 or offsets[0] != 0 or offsets[-1] != len(coords) or np.any(np.diff(offsets) < 0):
        raise InputError(f"offsets must rise from 0 to {len(coords)} (the number of points)")
    if len(flags) not in (1, len(offsets) - 1):
        raise InputError(f"offsets[0]: closed has {len(flags)} entries for {len(offsets) - 1} curves")
    return [coords[offsets[i]:offsets[i + 1]] for i in range(len(offsets) - 1)]


def _batch(coords, offsets, flags, chosen, levels, keep_ends, max_points, threads):
    """One native batch call (a Python rule: one curve at a time)."""
    if isinstance(chosen, Scheme):
        return chosen._native.subdivide_many(coords, offsets, flags, keep_ends, levels, max_points,
                                             None if threads is None else as_count("threads", threads))
    curves = _split_ragged(coords, offsets, flags)
    results = []
    for i, curve in enumerate(curves):
        try:
            results.append(chosen.subdivide(curve, levels, closed=bool(flags[0 if len(flags) == 1 else i]),
                                            keep_ends=keep_ends, max_points=max_points))
        except InputError as exc:
            raise InputError(f"curve {i}: {exc}") from None
    return _ragged(results)


def _ragged(arrays) -> tuple[np.ndarray, np.ndarray]:
    lengths = [len(a) for a in arrays]
    return (np.concatenate(arrays) if arrays else np.zeros((0, 2)),
            np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64))


def _smooth_curves(curves, flags, chosen, levels, *, keep_ends, max_points, threads, tolerance, max_segment,
                   keep_corners, corners, single=False) -> tuple[np.ndarray, np.ndarray]:
    """Curves smoothed whole or, with corners, in pieces; levels fixed (one batch call per kind of
    end) or chosen by accuracy (curve by curve). ``corners`` is None or a list per curve."""
    def where(i):
        return "" if single else f"curve {i}: "

    jobs, plans = [], []  # jobs: (points, closed, keep_ends, curve); plans: per curve a job, or its pieces
    for i, points in enumerate(curves):
        closed = bool(flags[i])
        listed = None if corners is None else corners[i]
        cut = None
        if keep_corners is not None or listed is not None:
            if not closed and not keep_ends:
                raise InputError(f"{where(i)}corners cut a curve into pieces that keep their ends: "
                                 "keep_ends=False does not go with keep_corners or corners")
            try:
                found = corner_indices(points, closed, keep_corners, listed) if len(points) else np.zeros(0, int)
            except InputError as exc:
                raise InputError(f"{where(i)}{exc}") from None
            if len(found) and len(points) >= 2:
                cut = pieces(points, closed, found)
        if cut is None:
            plans.append(len(jobs))
            jobs.append((points, closed, keep_ends, i))
            continue
        plan = []
        for piece in cut:
            if is_still(piece):
                plan.append(piece)
            else:
                plan.append(len(jobs))
                jobs.append((piece, False, True, i))
        plans.append(plan)
    if tolerance is not None or max_segment is not None:
        results = []
        for points, closed, ends, i in jobs:
            try:
                results.append(by_accuracy(chosen, as_points(points), closed, ends, max_points, tolerance, max_segment))
            except InputError as exc:
                raise InputError(f"{where(i)}{exc}") from None
    else:
        levels = 1 if levels is None else as_count("levels", levels)
        results = [None] * len(jobs)
        for ends in (True, False):
            chosen_jobs = [j for j, job in enumerate(jobs) if job[2] == ends]
            if not chosen_jobs:
                continue
            coords, offsets = _ragged([jobs[j][0] for j in chosen_jobs])
            try:
                out, out_offsets = _batch(coords, offsets, np.array([jobs[j][1] for j in chosen_jobs]), chosen,
                                          levels, ends, max_points, threads)
            except InputError as exc:
                message = str(exc)
                head, _, rest = message.partition(": ")
                if head.startswith("curve ") and head[6:].isdigit():
                    message = f"{where(jobs[chosen_jobs[int(head[6:])]][3])}{rest}"
                raise InputError(message) from None
            for k, j in enumerate(chosen_jobs):
                results[j] = out[out_offsets[k]:out_offsets[k + 1]]
    joined = []
    for i, plan in enumerate(plans):
        if isinstance(plan, int):  # smoothed whole
            curve = results[plan]
        else:
            curve = join([results[p] if isinstance(p, int) else p for p in plan], bool(flags[i]))
        if len(curve) > max_points:
            raise InputError(f"{where(i)}the joined pieces have {len(curve)} points, over the budget of {max_points}")
        joined.append(np.ascontiguousarray(curve, dtype=np.float64))
    return _ragged(joined)


#: Curves per batch call when smoothing a document, so that progress can be shown between calls.
CHUNK_POINTS = 1 << 16


def smooth_curves(curves, chosen, levels=None, *, keep_ends=True, max_points=DEFAULT_MAX_POINTS, threads=None,
                  tolerance=None, max_segment=None, keep_corners=None, corners=None, progress=None) -> None:
    """Smooth a document's ``Curve`` objects in place, in batch calls of about ``CHUNK_POINTS`` input
    points; errors name a curve by its ``where`` label (else ``curve i``); ``progress(done, total)`` is
    called after each batch with counts of curves."""
    chosen = _resolve(chosen, {})
    max_points = as_count("max_points", max_points)
    if (tolerance is not None or max_segment is not None) and levels is not None:
        raise InputError("give levels, or tolerance/max_segment to choose them, not both")
    start = 0
    while start < len(curves):
        stop, size = start, 0
        while stop < len(curves) and (stop == start or size < CHUNK_POINTS):
            size += len(curves[stop].points)
            stop += 1
        chunk = curves[start:stop]
        arrays = []
        for i, curve in enumerate(chunk):
            try:
                arrays.append(as_points(curve.points))
            except InputError as exc:
                raise InputError(f"{_label(curve, start + i)}: {exc}") from None
        try:
            coords, offsets = _smooth_curves(
                arrays, np.array([c.closed for c in chunk], dtype=bool), chosen, levels, keep_ends=bool(keep_ends),
                max_points=max_points, threads=threads, tolerance=tolerance, max_segment=max_segment,
                keep_corners=keep_corners, corners=None if corners is None else [corners] * len(chunk))
        except InputError as exc:
            head, _, rest = str(exc).partition(": ")
            if head.startswith("curve ") and head[6:].isdigit():
                k = int(head[6:])
                raise InputError(f"{_label(chunk[k], start + k)}: {rest}") from None
            raise
        for k, curve in enumerate(chunk):
            curve.points = coords[offsets[k]:offsets[k + 1]]
        start = stop
        if progress is not None:
            progress(start, len(curves))


def _label(curve, index: int) -> str:
    return curve.where or f"curve {index}"
