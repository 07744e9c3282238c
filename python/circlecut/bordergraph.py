"""The border graph of a collection of curves, so that shared borders stay shared (docs/topology.md).

The core builds it (``circlecut::borders``) by matching vertices exactly: *nodes* are the points where curves
stop running together (a line's ends; a vertex whose neighbours differ between the curves through
it), and *borders* are the pieces of the curves between nodes, each read once. Each curve is then the
sequence of borders it runs along, each forward or backward. A ring with no node at all is one closed
border, shared whole by the polygons it bounds (an island and the lake around it, say).

Vertices count as shared when they are exactly equal, after rounding them to a grid of ``snap`` when
one is given. Each border's vertices come from the first curve that runs along it, in that curve's
direction, so a curve that shares nothing is its own border, and smooths exactly as it does alone.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from . import _native
from .errors import InputError
from .ragged import Ragged

Points = NDArray[np.float64]
#: One flag per curve (closed or not).
Flags = Sequence[bool] | NDArray[np.bool_]


@dataclass
class BorderGraph:
    """``borders`` (vertices; a closed border without repeating its first), which borders are ``closed``
    (smoothed round), and ``native``, the core's graph (``_native.Borders``), which says per curve
    which borders it runs along and rebuilds the curves."""

    borders: Ragged
    closed: NDArray[np.bool_]
    native: _native.Borders | None = None
    _uses: list[list[tuple[int, bool]] | None] | None = field(default=None, repr=False)

    @property
    def uses(self) -> list[list[tuple[int, bool]] | None]:
        """Per curve, the borders it runs along, in order, each with ``True`` when forward; ``None`` for a
        curve outside the graph (it is smoothed alone)."""
        if self._uses is None:
            native = self.native
            if native is None:
                return []
            used, ways = native.use_borders.tolist(), native.use_forward.tolist()
            cuts, in_graph = native.use_offsets.tolist(), native.in_graph.tolist()
            self._uses = [
                list(zip(used[cuts[i] : cuts[i + 1]], ways[cuts[i] : cuts[i + 1]])) if in_graph[i] else None
                for i in range(len(in_graph))
            ]
        return self._uses

    def shares(self) -> bool:
        """Whether any border is run along by two curves or any curve runs along two borders."""
        if self.native is None:
            return False
        if (np.diff(self.native.use_offsets) > 1).any():
            return True
        return bool((np.bincount(self.native.use_borders, minlength=len(self.borders)) > 1).any())

    def first_users(self) -> NDArray[np.int64]:
        """Per border, the first curve that runs along it (every border has one)."""
        native = self.native
        if native is None:
            return np.zeros(0, dtype=np.int64)
        owners = np.repeat(np.arange(len(native.in_graph), dtype=np.int64), np.diff(native.use_offsets))
        used, first = np.unique(native.use_borders, return_index=True)
        out = np.zeros(len(self.borders), dtype=np.int64)
        out[used] = owners[first]
        return out

    def rebuilt(self, smoothed: Ragged, closed: Flags) -> tuple[Ragged, NDArray[np.bool_]]:
        """Every curve rebuilt from the smoothed borders: borders end to end, each junction once; a closed
        curve does not repeat its first point. A curve outside the graph comes out empty; the flags
        say which those are."""
        if self.native is None:
            empty = np.zeros(len(closed) + 1, dtype=np.int64)
            return Ragged(np.zeros((0, 2)), empty), np.ones(len(closed), dtype=bool)
        points, cuts = self.native.rebuild(smoothed.coords, smoothed.offsets, np.asarray(closed, dtype=bool))
        return Ragged(points, cuts), ~self.native.in_graph


def shared_graph(
    curves: Sequence[Points], closed: Flags, topology: bool, snap: float | None
) -> tuple[BorderGraph, Ragged] | None:
    """The border graph of a collection whose borders are to stay shared (``topology``), and the curves as
    it sees them; None when no border is shared (each curve then goes alone): one curve, a non-finite
    point, or a graph in which nothing is shared."""
    if not topology or len(curves) < 2:
        return None
    ragged = Ragged.of(curves)
    if not np.isfinite(ragged.coords).all():
        return None
    graph, seen = build(ragged, closed, snap)
    return (graph, seen) if graph.shares() else None


def corner_positions(
    graph: BorderGraph, curves: Sequence[Points], corners: Sequence[int] | None
) -> list[list[int] | None]:
    """``corners`` (vertex indices of every curve) as positions on the borders: a border vertex is a
    corner where it is one of a curve that runs along the border."""
    marked: set[tuple[float, float]] = set()
    for points in curves:
        for index in corners or ():
            if 0 <= index < len(points):
                marked.add((float(points[index][0]), float(points[index][1])))
    out: list[list[int] | None] = []
    for border in graph.borders:
        hits = [k for k, (x, y) in enumerate(border.tolist()) if (x, y) in marked]
        out.append(hits or None)
    return out


def build(curves: Sequence[Points], closed: Flags, snap: float | None = None) -> tuple[BorderGraph, Ragged]:
    """The border graph of ``curves`` (closed ones without their repeated first point), and the curves
    as the graph sees them (rounded to the grid of ``snap`` when it is given, repeats then dropped)."""
    flags = np.asarray(closed, dtype=bool)
    if snap is not None:
        curves = [
            _snapped(np.asarray(c, dtype=np.float64).reshape(-1, 2), snap, bool(flags[i])) for i, c in enumerate(curves)
        ]
    ragged = Ragged.of(curves)
    if not len(ragged):
        return BorderGraph(Ragged.of([]), np.zeros(0, dtype=bool)), ragged
    native = _native.Borders(ragged.coords, ragged.offsets, flags)
    return BorderGraph(Ragged(native.coords, native.offsets), native.closed, native), ragged


def _snapped(points: Points, snap: float, is_closed: bool) -> Points:
    """``points`` rounded to the grid of ``snap``, a point equal to the one before it dropped (and a
    closed curve's last points equal to its first)."""
    if not len(points):
        return points
    with np.errstate(over="ignore", invalid="ignore"):
        rounded = np.round(points / snap) * snap
    if not np.isfinite(rounded).all():
        largest = float(np.abs(points).max())
        raise InputError(f"snap {snap:g} is too fine for coordinates as large as {largest:g}: the grid overflows")
    keep = np.concatenate([[True], (np.diff(rounded, axis=0) != 0).any(axis=1)])
    rounded = rounded[keep]
    if is_closed:
        while len(rounded) > 1 and (rounded[-1] == rounded[0]).all():
            rounded = rounded[:-1]
    return np.ascontiguousarray(rounded)
