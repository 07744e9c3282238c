"""The one smoothing path: curves in, curves out, whatever they came from (an array, a batch, a
document of any format, a GeoDataFrame).

1. Curves with corners (``keep_corners``, ``corners``) are cut into open pieces that keep their ends.
2. The point budget is checked for the whole call before any work (fixed levels), or as each curve's
   level is chosen (``tolerance``, ``max_segment``).
3. Fixed levels run as native batch calls of about ``CHUNK_POINTS`` input points each (progress is
   reported between them); accuracy runs curve by curve.
4. Pieces are joined again; errors name the caller's curve (its label, or ``curve i``).

The scheme is any circlecut scheme object (it brings its own ``_run``, ``_batch`` and ``_layout``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._checks import NATIVE_MAX
from .accuracy import by_accuracy
from .corners import corner_indices, is_still, join, pieces
from .errors import InputError, Located, TooManyPointsError, relabel
from .options import Options

#: Input points per native batch call of a document, so that progress can be shown between calls.
CHUNK_POINTS = 1 << 16

Points = NDArray[np.float64]
Progress = Callable[[int, int], None]


class _Job:
    """A curve, or a piece of one, to smooth: its points, closure, ends and the caller's curve."""

    __slots__ = ("closed", "keep_ends", "owner", "points")

    def __init__(self, points: Points, closed: bool, keep_ends: bool, owner: int):
        self.points, self.closed, self.keep_ends, self.owner = points, closed, keep_ends, owner


def smooth_arrays(
    chosen: Any,
    curves: Sequence[Points],
    closed: NDArray[np.bool_],
    options: Options,
    *,
    labels: Sequence[str | None] | None = None,
    single: bool = False,
    progress: Progress | None = None,
) -> tuple[Points, NDArray[np.int64]]:
    """Every curve smoothed by ``chosen`` with ``options``: the results as ragged arrays
    ``(coords, offsets)``. ``closed`` has one flag per curve; ``labels`` name the curves in errors
    (``None``: ``curve i``; ``single``: no name at all)."""

    def name(i: int) -> str | None:
        if single:
            return None
        label = labels[i] if labels is not None else None
        return label or f"curve {i}"

    def blame(error: Exception, i: int) -> Exception:
        label = name(i)
        return relabel(error, label, curve=i) if label is not None and isinstance(error, Located) else error

    jobs, plans = _plan(curves, closed, options, blame)
    if options.by_accuracy:
        results = _by_accuracy(chosen, jobs, options, blame, progress)
    else:
        results = _fixed_levels(chosen, jobs, options, blame, progress)
    joined = []
    for i, plan in enumerate(plans):
        curve = (
            results[plan]
            if isinstance(plan, int)
            else join([results[p] if isinstance(p, int) else p for p in plan], bool(closed[i]))
        )
        joined.append(np.ascontiguousarray(curve, dtype=np.float64))
    return _ragged(joined)


def _plan(
    curves: Sequence[Points], closed: NDArray[np.bool_], options: Options, blame: Callable[[Exception, int], Exception]
) -> tuple[list[_Job], list[Any]]:
    """The jobs, and per curve its job or its pieces (a job index, or a still piece passed through)."""
    jobs: list[_Job] = []
    plans: list[Any] = []
    for i, points in enumerate(curves):
        is_closed = bool(closed[i])
        cut = None
        if options.cuts_corners:
            try:
                if not is_closed and not options.keep_ends:
                    raise InputError(
                        "corners cut a curve into pieces that keep their ends: "
                        "keep_ends=False does not go with keep_corners or corners"
                    )
                found = (
                    corner_indices(points, is_closed, options.keep_corners, options.corners)
                    if len(points)
                    else np.zeros(0, int)
                )
            except InputError as exc:
                raise blame(exc, i) from None
            if len(found) and len(points) >= 2:
                cut = pieces(points, is_closed, found)
        if cut is None:
            plans.append(len(jobs))
            jobs.append(_Job(points, is_closed, options.keep_ends, i))
            continue
        plan: list[Any] = []
        for piece in cut:
            if is_still(piece):
                plan.append(piece)
            else:
                plan.append(len(jobs))
                jobs.append(_Job(piece, False, True, i))
        plans.append(plan)
    return jobs, plans


def _fixed_levels(
    chosen: Any,
    jobs: list[_Job],
    options: Options,
    blame: Callable[[Exception, int], Exception],
    progress: Progress | None,
) -> list[Points]:
    """Every job at ``options.levels``, the budget checked for all of them first, in batch calls of
    about ``CHUNK_POINTS`` input points (one kind of ends per call); a lone curve in one call of its
    own (it may stream its levels and share them among threads)."""
    levels = options.level_count
    _check_budget(chosen, jobs, levels, options.max_points)
    results: list[Points] = [np.zeros((0, 2))] * len(jobs)
    done = 0
    for ends in (True, False):
        run = options.run(keep_ends=ends)
        chosen_jobs = [j for j, job in enumerate(jobs) if job.keep_ends == ends]
        start = 0
        while start < len(chosen_jobs):
            stop, size = start, 0
            while stop < len(chosen_jobs) and (stop == start or size < CHUNK_POINTS):
                size += len(jobs[chosen_jobs[stop]].points)
                stop += 1
            chunk = chosen_jobs[start:stop]
            try:
                if len(chunk) == 1:
                    job = jobs[chunk[0]]
                    results[chunk[0]] = chosen._run(job.points, levels, job.closed, run)
                else:
                    coords, offsets = _ragged([jobs[j].points for j in chunk])
                    flags = np.array([jobs[j].closed for j in chunk], dtype=bool)
                    out, out_offsets = chosen._batch(coords, offsets, flags, levels, run)
                    for k, j in enumerate(chunk):
                        results[j] = out[out_offsets[k] : out_offsets[k + 1]]
            except (InputError, MemoryError) as exc:
                inner = getattr(exc, "curve", None)
                owner = jobs[chunk[inner if inner is not None and len(chunk) > 1 else 0]].owner
                raise blame(exc, owner) from None
            done += len(chunk)
            start = stop
            if progress is not None:
                progress(done, len(jobs))
    return results


def _check_budget(chosen: Any, jobs: list[_Job], levels: int, max_points: int) -> None:
    """The whole call's output within the budget, before any work. A curve the core refuses for its
    own reason (too few points, say) counts as empty here: its batch call names it."""
    sizes: dict[tuple[int, bool, bool], int] = {}
    total = 0
    for job in jobs:
        key = (len(job.points), job.closed, job.keep_ends)
        if key not in sizes:
            try:
                sizes[key] = chosen.level_sizes(key[0], levels, closed=key[1], keep_ends=key[2], max_points=NATIVE_MAX)[
                    -1
                ]
            except TooManyPointsError:
                sizes[key] = NATIVE_MAX + 1
            except InputError:
                sizes[key] = 0
        total += sizes[key]
    if total > max_points:
        size = "more than 2**64" if total > NATIVE_MAX else str(total)
        raise TooManyPointsError(
            f"the output would have {size} points after {levels} levels, over the budget of {max_points} points"
        )


def _by_accuracy(
    chosen: Any,
    jobs: list[_Job],
    options: Options,
    blame: Callable[[Exception, int], Exception],
    progress: Progress | None,
) -> list[Points]:
    """Every job at the levels its accuracy chooses, with one budget for all of them."""
    results = []
    left = options.max_points
    for k, job in enumerate(jobs):
        try:
            curve = by_accuracy(
                chosen,
                job.points,
                job.closed,
                options.with_(max_points=left).run(job.keep_ends),
                options.tolerance,
                options.max_segment,
            )
        except (InputError, MemoryError) as exc:
            raise blame(exc, job.owner) from None
        left -= len(curve)
        results.append(curve)
        if progress is not None:
            progress(k + 1, len(jobs))
    return results


def _ragged(arrays: Sequence[Points]) -> tuple[Points, NDArray[np.int64]]:
    lengths = [len(a) for a in arrays]
    return (
        np.concatenate(arrays) if len(arrays) else np.zeros((0, 2)),
        np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64),
    )
