"""Choosing the number of levels by accuracy instead of by count: ``tolerance`` and ``max_segment``."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _native
from ._checks import NATIVE_MAX
from .errors import BadValueError, InputError, NotSettlingError, TooManyPointsError

MAX_LEVELS: int = int(_native.tolerances()["MAX_LEVELS"])
FINEST_TOLERANCE: float = float(_native.tolerances()["FINEST_TOLERANCE"])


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


#: The ratio of successive level distances assumed at least, when bounding the distance to the limit
#: curve: a curve with a continuous tangent converges at least this fast once its cuts settle
#: (measured: 1/4 for every scheme here, from level 2 on, on the paper's shapes).
SLOWEST_DECAY = 0.25
#: A ratio above this means the levels have not settled yet: no bound is trusted.
UNSETTLED_DECAY = 0.9
#: Levels in a row with a ratio above ``UNSETTLED_DECAY``, from level 3 on, after which a tolerance
#: is given up on: the curve's levels do not settle.
UNSETTLED_LEVELS = 3


def choose_level(
    chosen: Any,
    points: NDArray[np.float64],
    closed: bool,
    run: _native.Run,
    tolerance: float | None,
    max_segment: float | None,
) -> tuple[int, float]:
    """The fewest levels whose curve lies within ``tolerance / 2`` of the scheme's limit curve and has
    no edge longer than ``max_segment`` (either may be None), and that bound on its distance to the
    limit (0 without a tolerance).

    The bound: ``d_L`` (``level_distance`` from level L to level L + 1) times ``1 / (1 − r)``, the sum
    of the distances of all later levels if each is at most ``r`` times the one before, with ``r`` the
    last measured ratio ``d_L / d_{L−1}`` or ``SLOWEST_DECAY``, whichever is larger."""
    keep_ends, max_points = run.keep_ends, run.max_points
    if tolerance is not None and len(points) and np.isfinite(points).all():  # else the core refuses it
        half = float((points.max(axis=0) / 2 - points.min(axis=0) / 2).max())  # halved: no overflow
        if tolerance < 2 * FINEST_TOLERANCE * half:
            raise BadValueError(
                f"tolerance {tolerance:g} is finer than float64 can show on a curve {2 * half:g} across "
                f"(at least {2 * FINEST_TOLERANCE * half:.2g}, {FINEST_TOLERANCE:g} of it)"
            )
    offset = 1 if (not closed and keep_ends and chosen.vertex_slots == 0) else 0
    unlimited = _native.Run(NATIVE_MAX, run.threads, keep_ends)
    curve, before, unsettled = points, None, 0
    for level in range(MAX_LEVELS + 1):
        long_edges = max_segment is not None and longest_edge(curve, closed) > max_segment
        # A scheme whose levels carry normals makes the next level from the input again, not from this one.
        restart = chosen._layout.carries_normals
        source, steps = (points, level + 1) if restart else (curve, 1)
        size = chosen._layout.level_sizes(len(source), steps, closed, unlimited)[-1]
        if size > max_points:
            what = "max_segment" if long_edges else "tolerance"
            raise TooManyPointsError(
                f"{what} is not reached within the point budget: level {level + 1} would have "
                f"{size} points, over the budget of {max_points}"
            )
        finer = chosen._run(source, steps, closed, unlimited)
        distance = level_distance(curve, finer, chosen.arity, closed, offset) if tolerance is not None else 0.0
        ratio = max(distance / before, SLOWEST_DECAY) if before else 0.5
        bound = distance / (1 - ratio) if ratio < UNSETTLED_DECAY else np.inf
        unsettled = unsettled + 1 if ratio >= UNSETTLED_DECAY and level >= 3 else 0
        if tolerance is not None and unsettled >= UNSETTLED_LEVELS and bound > tolerance / 2:
            raise NotSettlingError(
                f"tolerance {tolerance:g} is not reached: the levels do not settle (from one level to the next "
                f"the curve moves {distance:.3g} at level {level}, as much as {UNSETTLED_LEVELS} levels before)"
            )
        if not long_edges and (tolerance is None or bound <= tolerance / 2):
            return level, bound
        curve, before = finer, distance
    raise InputError(f"tolerance {tolerance} not reached in {MAX_LEVELS} levels")


def thinned(
    chosen: Any,
    points: NDArray[np.float64],
    level: int,
    closed: bool,
    run: _native.Run,
    tolerance: float | None,
    bound: float,
) -> NDArray[np.float64]:
    """Level ``level`` of ``points``, with every point dropped whose removal keeps it within
    ``tolerance − bound`` of itself (Douglas–Peucker): within ``tolerance`` of the limit curve, with
    about as few points as that needs. Without a tolerance, or at level 0, the level itself."""
    curve = chosen._run(points, level, closed, run)
    if tolerance is None or level == 0 or len(curve) < 3:
        return curve
    kept = _native.simplify(curve, max(tolerance - bound, 0.0), closed)
    return np.ascontiguousarray(curve[kept])


def by_accuracy(
    chosen: Any,
    points: NDArray[np.float64],
    closed: bool,
    run: _native.Run,
    tolerance: float | None,
    max_segment: float | None,
) -> NDArray[np.float64]:
    """The curve ``tolerance`` and ``max_segment`` ask for (see ``choose_level`` and ``thinned``;
    with ``max_segment`` no point is dropped, so that no edge grows)."""
    level, bound = choose_level(chosen, points, closed, run, tolerance, max_segment)
    return thinned(chosen, points, level, closed, run, None if max_segment is not None else tolerance, bound)
