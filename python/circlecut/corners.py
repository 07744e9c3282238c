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
from numpy.typing import NDArray

from . import _native
from ._checks import core_error
from .errors import InputError, relabel
from .ragged import Ragged


def turning_degrees(points: np.ndarray, closed: bool) -> NDArray[np.float64]:
    """The turning angle at every vertex in degrees; 0 where it is not defined (the ends of an open
    curve, a curve of one distinct point). The core's (``circlecut::turning_degrees``)."""
    return _native.turning_degrees(np.require(points, np.float64, ["C", "A"]).reshape(-1, 2), bool(closed))


def corner_indices(
    points: np.ndarray, closed: bool, keep_corners: float | None = None, corners: Sequence[int] | None = None
) -> NDArray[np.int64]:
    """The sorted indices of the vertices that stay sharp: those turning by at least ``keep_corners``
    degrees and those listed in ``corners``. A corner inside a run of repeated points marks the whole
    run, so that no piece starts or ends on a zero-length edge."""
    curve = Ragged.of([np.asarray(points, dtype=np.float64).reshape(-1, 2)])
    try:
        found, _ = corners_of(curve, [closed], keep_corners, corners)
    except InputError as exc:
        raise relabel(exc, exc.label, None) from None  # one curve: not "curve 0"
    return found


def corners_of(
    curves: Ragged,
    closed: Sequence[bool] | NDArray[np.bool_],
    keep_corners: float | None,
    corners: Sequence[int] | Sequence[Sequence[int] | None] | None,
    per_curve: bool = False,
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Every curve's corners in one call to the core (``circlecut::corners_of_batch``), as a ragged
    array of indices (values, offsets): curve ``i``'s are ``values[offsets[i]:offsets[i + 1]]``.
    ``corners`` is one list for every curve, or with ``per_curve`` a list (or None) per curve. A
    curve with a non-finite point has none; an error names its curve (``curve N``)."""
    flags = np.ascontiguousarray(closed, dtype=bool)
    values, cuts = listed_corners(corners, per_curve, curves)
    return _native.corners(
        curves.coords,
        curves.offsets,
        flags,
        keep_corners,
        values if values is not None else np.zeros(0, np.int64),
        cuts,
    )


def listed_corners(
    corners: Sequence[int] | Sequence[Sequence[int] | None] | None, per_curve: bool, curves: Ragged
) -> tuple[NDArray[np.int64] | None, NDArray[np.int64] | None]:
    """Corners listed by index as the core takes them: the values (None: none listed) and, with
    ``per_curve`` (a list or None per curve), where each curve's start. A negative index, which the
    core's unsigned indices cannot hold, is refused here in the core's words."""
    if corners is None:
        return None, None
    cuts: NDArray[np.int64] | None = None
    if per_curve:
        lists = [np.asarray(c if c is not None else [], dtype=np.int64) for c in corners]
        cuts = np.zeros(len(lists) + 1, dtype=np.int64)
        np.cumsum([len(c) for c in lists], out=cuts[1:])
        values = np.concatenate(lists) if lists else np.zeros(0, dtype=np.int64)
    else:
        values = np.asarray(corners, dtype=np.int64).reshape(-1)
    if (values < 0).any():
        at = int(np.flatnonzero(values < 0)[0])
        curve = 0 if cuts is None else int(np.searchsorted(cuts, at, side="right") - 1)
        entry = at if cuts is None else at - int(cuts[curve])
        points = int(curves.offsets[curve + 1] - curves.offsets[curve]) if len(curves) else 0
        error = core_error("bad_corner", entry=entry, value=int(values[at]), points=points)
        raise relabel(error, None, curve)
    return np.ascontiguousarray(values), cuts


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


def is_one_point(piece: np.ndarray) -> bool:
    """A piece of one repeated point: passed through, not smoothed."""
    return bool(np.all(piece == piece[:1]))


def join(smoothed: list[np.ndarray], closed: bool) -> np.ndarray:
    """The pieces one after another, each shared corner once; a closed curve does not repeat its
    first corner at the end."""
    if closed:
        return np.concatenate([p[:-1] for p in smoothed])
    return np.concatenate([smoothed[0]] + [p[1:] for p in smoothed[1:]])
