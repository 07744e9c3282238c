"""Levels chosen by accuracy instead of by count: ``tolerance`` and ``max_segment``.

The core plans them for every native scheme, a whole batch in one call (``circlecut::smooth_many``;
docs/schemes.md, "Levels by accuracy"). A user's numpy rule (``NonlinearScheme``) is not the core's
to run, so ``smooth_in_python`` makes the same plan for it here, level by level, with the core's
tolerances and the core's messages. ``level_distance`` and ``longest_edge`` measure curves.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from . import _native
from ._checks import NATIVE_MAX, core_error
from .errors import InputError, relabel

if TYPE_CHECKING:
    from .options import Options

#: A ragged batch smoothed: coordinates, offsets, each curve's level and its bound on the distance
#: to the limit curve, and the points the budget counted (as ``circlecut::Smoothed``).
Smoothed = tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64], NDArray[np.float64], int]

_THRESHOLDS = _native.thresholds()
MAX_LEVELS: int = int(_THRESHOLDS["MAX_LEVELS"])
FINEST_TOLERANCE: float = float(_THRESHOLDS["FINEST_TOLERANCE"])
SLOWEST_DECAY: float = float(_THRESHOLDS["SLOWEST_DECAY"])
UNSETTLED_DECAY: float = float(_THRESHOLDS["UNSETTLED_DECAY"])
UNSETTLED_LEVELS: int = int(_THRESHOLDS["UNSETTLED_LEVELS"])


def level_distance(
    coarse: NDArray[np.float64], fine: NDArray[np.float64], arity: int, closed: bool, offset: int = 0
) -> float:
    """An upper bound of the Hausdorff distance between a level and the next, from their canonical
    order (``circlecut::level_distance``: each point measured against the few edges it can be near)."""
    return _native.level_distance(
        np.ascontiguousarray(coarse, dtype=np.float64),
        np.ascontiguousarray(fine, dtype=np.float64),
        arity,
        closed,
        offset,
    )


def longest_edge(points: NDArray[np.float64], closed: bool) -> float:
    """0 for a curve without edges (the core then refuses it for its own reason)."""
    p = np.vstack([points, points[:1]]) if closed else points
    return float(np.hypot(*np.diff(p, axis=0).T).max(initial=0.0))


def choose_level(chosen: Any, points: NDArray[np.float64], closed: bool, options: Options) -> tuple[int, float]:
    """The level ``options.tolerance`` and ``options.max_segment`` choose for one curve, and its bound
    on the distance to the limit curve (0 without a tolerance)."""
    points = np.require(points, np.float64, ["C", "A"])
    offsets = np.array([0, len(points)], dtype=np.int64)
    _, _, levels, bounds, _ = chosen._smooth(points, offsets, np.array([closed]), options.request(thin=False))
    return int(levels[0]), float(bounds[0])


def smooth_in_python(
    chosen: Any,
    coords: NDArray[np.float64],
    offsets: NDArray[np.int64],
    closed: NDArray[np.bool_],
    request: _native.Request,
    ceilings: NDArray[np.int64] | None = None,
) -> Smoothed:
    """``circlecut::smooth_many`` for a scheme the core cannot run, curve by curve."""
    results, levels, bounds, counted = [], [], [], 0
    for i in range(len(offsets) - 1):
        points = np.ascontiguousarray(coords[offsets[i] : offsets[i + 1]])
        flag = bool(closed[0 if len(closed) == 1 else i])
        ceiling = MAX_LEVELS if ceilings is None else int(ceilings[i])
        try:
            if request.tolerance is None and request.max_segment is None:
                level, bound = min(request.levels or 1, ceiling), 0.0
                curve = chosen._run(points, level, flag, request)
                size = len(curve)
            else:
                curve, level, bound, size = _choose(chosen, points, flag, request, ceiling)
        except InputError as exc:
            raise relabel(exc, None, i) from None
        results.append(curve)
        levels.append(level)
        bounds.append(bound)
        counted += size
    lengths = [len(r) for r in results]
    return (
        np.concatenate(results) if results else np.zeros((0, 2)),
        np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64),
        np.array(levels, dtype=np.int64),
        np.array(bounds, dtype=np.float64),
        counted,
    )


def _choose(
    chosen: Any, points: NDArray[np.float64], closed: bool, request: _native.Request, ceiling: int
) -> tuple[NDArray[np.float64], int, float, int]:
    """One curve as the core's ``accuracy::choose`` plans it: the fewest levels within
    ``tolerance / 2`` of the limit (the bound: the last level distance over ``1 − r``, ``r`` the last
    ratio of level distances or ``SLOWEST_DECAY``) with no edge over ``max_segment``, thinned."""
    tolerance, max_segment, budget = request.tolerance, request.max_segment, request.max_points
    chosen._run(points, 0, closed, request)  # the core's checks of the points
    if tolerance is not None:
        extent = 2 * float((points.max(axis=0) / 2 - points.min(axis=0) / 2).max())  # halved: no overflow
        if tolerance < FINEST_TOLERANCE * extent:
            finest = format(FINEST_TOLERANCE * extent, ".2g")
            raise core_error("too_fine", tolerance=tolerance, extent=extent, finest=finest, fraction=FINEST_TOLERANCE)
    offset = 1 if (not closed and request.keep_ends and chosen.vertex_slots == 0) else 0
    unlimited = _native.Request(NATIVE_MAX, request.threads, request.keep_ends)
    curve, before, unsettled = points, 0.0, 0
    for level in range(min(MAX_LEVELS, ceiling) + 1):
        long_edges = max_segment is not None and longest_edge(curve, closed) > max_segment
        if tolerance is None and (not long_edges or level == ceiling):
            return curve, level, 0.0, len(curve)
        size = chosen._layout.level_sizes(len(curve), 1, closed, unlimited)[-1]
        if size > budget:
            goal = "max_segment" if long_edges else "tolerance"
            raise core_error("goal_over_budget", goal=goal, level=level + 1, size=size, budget=budget)
        finer = chosen._run(curve, 1, closed, unlimited)
        if tolerance is None:
            curve = finer
            continue
        distance = level_distance(curve, finer, chosen.arity, closed, offset)
        ratio = max(distance / before, SLOWEST_DECAY) if before > 0 else 0.5
        bound = distance / (1 - ratio) if ratio < UNSETTLED_DECAY else float("inf")
        unsettled = unsettled + 1 if ratio >= UNSETTLED_DECAY and level >= 3 else 0
        if unsettled >= UNSETTLED_LEVELS and bound > tolerance / 2:
            moved = format(distance, ".3g")
            raise core_error("not_settling", tolerance=tolerance, distance=moved, level=level, levels=UNSETTLED_LEVELS)
        if (not long_edges and bound <= tolerance / 2) or level == ceiling:
            size = len(curve)
            if request.thin and max_segment is None and level > 0 and size >= 3:
                curve = np.ascontiguousarray(curve[_native.simplify(curve, max(tolerance - bound, 0.0), closed)])
            return curve, level, bound, size
        curve, before = finer, distance
    raise core_error("too_many_levels", levels=MAX_LEVELS + 1, max=MAX_LEVELS)
