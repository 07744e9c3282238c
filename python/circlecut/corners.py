"""Sharp corners: a curve is cut at its corners into open pieces that keep their ends, each piece is
smoothed, and the pieces are joined again, so that a corner stays exactly where it was and a straight
run between two corners stays straight.

A vertex's turning angle is the angle between the directions into and out of it, from its nearest
distinct neighbours (repeated points do not hide a corner): 0° straight on, 180° a hairpin. The ends
of an open curve are corners already (they are kept).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .errors import InputError


def turning_degrees(points: np.ndarray, closed: bool) -> np.ndarray:
    """The turning angle at every vertex in degrees; 0 where it is not defined (the ends of an open
    curve, a curve of one distinct point)."""
    n = len(points)
    angles = np.zeros(n)
    if n < 3:
        return angles
    # Scaled by a power of two (exactly) so that differences, and their products, neither overflow
    # near the largest float64 nor underflow near the smallest.
    largest = float(np.abs(points).max())
    if largest > 0:
        points = np.ldexp(points, -np.frexp(largest)[1])
    # Runs of repeated points count as one vertex: the turn is measured between distinct neighbours.
    step = np.diff(np.vstack([points, points[:1]]) if closed else points, axis=0)
    moves = np.flatnonzero(np.any(step != 0, axis=1))  # edge i runs from point i to point i + 1
    if len(moves) < 2:
        return angles
    incoming, outgoing = step[moves[:-1]], step[moves[1:]]
    at = moves[1:]  # the vertex where edge moves[k] ends and the next moving edge starts
    if closed:
        incoming, outgoing = np.vstack([step[moves[-1:]], incoming]), np.vstack([step[moves[:1]], outgoing])
        at = np.concatenate([moves[:1], at])
    cross = incoming[:, 0] * outgoing[:, 1] - incoming[:, 1] * outgoing[:, 0]
    dot = np.einsum("ij,ij->i", incoming, outgoing)
    angles[at % n] = np.degrees(np.arctan2(np.abs(cross), dot))
    return angles


def corner_indices(
    points: np.ndarray, closed: bool, keep_corners: float | None = None, corners: Sequence[int] | None = None
) -> np.ndarray:
    """The sorted indices of the vertices that stay sharp: those turning by at least ``keep_corners``
    degrees and those listed in ``corners``. A corner inside a run of repeated points marks the whole
    run, so that no piece starts or ends on a zero-length edge."""
    n = len(points)
    marked = np.zeros(n, dtype=bool)
    if keep_corners is not None:
        if isinstance(keep_corners, bool) or not isinstance(keep_corners, (int, float)) or not 0 < keep_corners <= 180:
            raise InputError(f"keep_corners must be an angle in degrees in (0, 180], got {keep_corners!r}")
        marked |= turning_degrees(points, closed) >= keep_corners
    if corners is not None:
        listed = np.asarray(corners)
        if listed.ndim != 1 or (listed.size and listed.dtype.kind not in "iu"):
            raise InputError(f"corners must be a list of vertex indices, got {corners!r}"[:120])
        for i, index in enumerate(listed.tolist()):
            if not 0 <= index < n:
                raise InputError(f"corners: entry {i} is {index}, not a vertex index of a curve of {n} points")
        marked[listed.astype(np.int64)] = True
    if not closed:
        marked[[0, -1]] = True
    # Spread each mark over its run of repeated points (for a closed curve, round the seam too).
    run = np.concatenate([[0], np.cumsum(np.any(points[1:] != points[:-1], axis=1))])
    if closed and run[-1] > 0 and np.all(points[-1] == points[0]):
        run[run == run[-1]] = 0
    marked_run = np.zeros(run.max() + 1, dtype=bool)
    np.logical_or.at(marked_run, run, marked)
    marked = marked_run[run]
    return np.flatnonzero(marked)


def pieces(points: np.ndarray, closed: bool, corners: np.ndarray) -> list[np.ndarray]:
    """The open pieces between consecutive corners, each from one corner to the next, both included.
    A closed curve's pieces go round from its first corner back to it."""
    if closed:
        if len(corners) == 0:
            raise ValueError("a closed curve without corners is not cut")
        ring = np.vstack([points, points[: corners[0] + 1]])
        ends = np.append(corners, corners[0] + len(points))
        return [ring[a : b + 1] for a, b in zip(ends[:-1], ends[1:])]
    return [points[a : b + 1] for a, b in zip(corners[:-1], corners[1:])]


def is_still(piece: np.ndarray) -> bool:
    """A piece of one repeated point: passed through, not smoothed."""
    return bool(np.all(piece == piece[:1]))


def join(smoothed: list[np.ndarray], closed: bool) -> np.ndarray:
    """The pieces one after another, each shared corner once; a closed curve does not repeat its
    first corner at the end."""
    if closed:
        return np.concatenate([p[:-1] for p in smoothed])
    return np.concatenate([smoothed[0]] + [p[1:] for p in smoothed[1:]])
