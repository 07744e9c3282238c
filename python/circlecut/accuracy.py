"""Choosing the number of levels by accuracy instead of by count: ``tolerance`` and ``max_segment``."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _native
from ._checks import NATIVE_MAX
from .errors import InputError, TooManyPointsError

MAX_LEVELS: int = int(_native.tolerances()["MAX_LEVELS"])


def _segment_distance(
    points: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Distance from each of ``points`` to the segment from ``a`` to ``b`` (row by row)."""
    d = b - a
    dd = np.einsum("ij,ij->i", d, d)
    t = np.divide(np.einsum("ij,ij->i", points - a, d), dd, out=np.zeros(len(points)), where=dd > 0)
    foot = a + np.clip(t, 0, 1)[:, None] * d
    return np.hypot(*(points - foot).T)


def level_distance(
    coarse: NDArray[np.float64], fine: NDArray[np.float64], arity: int, closed: bool, offset: int = 0
) -> float:
    """An upper bound of the Hausdorff distance between a level and the next, from their canonical
    order: a point of the next level is measured against the three edges of the level it came from,
    and a vertex of the level against the next level's edges around its own points. Every minimum is
    taken over fewer segments than the true one, so the result is at least the true distance."""
    n, m = len(coarse), len(fine)
    ring_a = np.vstack([coarse, coarse[:1]]) if closed else coarse
    edges_a = len(ring_a) - 1
    source = np.clip((np.arange(m) - offset) // arity, 0, edges_a - 1)
    best = np.full(m, np.inf)
    for shift in (-1, 0, 1):
        k = source + shift
        k = k % edges_a if closed else np.clip(k, 0, edges_a - 1)
        best = np.minimum(best, _segment_distance(fine, ring_a[k], ring_a[k + 1]))
    ring_b = np.vstack([fine, fine[:1]]) if closed else fine
    edges_b = len(ring_b) - 1
    centre = np.arange(n) * arity + offset
    back = np.full(n, np.inf)
    for shift in range(-arity - 1, arity + 2):
        j = centre + shift
        j = j % edges_b if closed else np.clip(j, 0, edges_b - 1)
        back = np.minimum(back, _segment_distance(coarse, ring_b[j], ring_b[j + 1]))
    return float(max(best.max(), back.max()))


def longest_edge(points: NDArray[np.float64], closed: bool) -> float:
    p = np.vstack([points, points[:1]]) if closed else points
    return float(np.hypot(*np.diff(p, axis=0).T).max())


def by_accuracy(
    chosen: Any,
    points: NDArray[np.float64],
    closed: bool,
    run: _native.Run,
    tolerance: float | None,
    max_segment: float | None,
) -> NDArray[np.float64]:
    """Subdivide until the curve is within ``tolerance`` of its next level and no edge is longer than
    ``max_segment`` (either may be None); the curve at that level. ``chosen`` is a scheme object;
    ``run`` its budget and ends."""
    keep_ends, max_points = run.keep_ends, run.max_points
    offset = 1 if (not closed and keep_ends and chosen.vertex_slots == 0) else 0
    unlimited = _native.Run(NATIVE_MAX, run.threads, keep_ends)
    curve = points
    for level in range(MAX_LEVELS + 1):
        long_edges = max_segment is not None and longest_edge(curve, closed) > max_segment
        size = chosen._layout.level_sizes(len(curve), 1, closed, unlimited)[-1]
        if size > max_points:
            what = "max_segment" if long_edges else "tolerance"
            raise TooManyPointsError(
                f"{what} is not reached within the point budget: level {level + 1} would have "
                f"{size} points, over the budget of {max_points}"
            )
        finer = chosen._run(curve, 1, closed, unlimited)
        if not long_edges and (
            tolerance is None or level_distance(curve, finer, chosen.arity, closed, offset) <= tolerance
        ):
            # The same curve as asking for these levels directly (one frame for all of them).
            return chosen._run(points, level, closed, run)
        curve = finer
    raise InputError(f"tolerance {tolerance} not reached in {MAX_LEVELS} levels")
