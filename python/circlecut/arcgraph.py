"""The arc graph of a collection of curves, so that shared borders stay shared (docs/topology.md).

The core builds it (``circlecut::borders``) by matching vertices exactly: *nodes* are the points where curves
stop running together (a line's ends; a vertex whose neighbours differ between the curves through
it), and *arcs* are the pieces of the curves between nodes, each read once. Each curve is then the
sequence of arcs it runs along, each forward or backward. A ring with no node at all is one closed
arc, shared whole by the polygons it bounds (an island and the lake around it, say).

Vertices count as shared when they are exactly equal, after rounding them to a grid of ``snap`` when
one is given. Each arc's vertices come from the first curve that runs along it, in that curve's
direction, so a curve that shares nothing is its own arc, and smooths exactly as it does alone.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from . import _native

Points = NDArray[np.float64]
#: One flag per curve (closed or not).
Flags = Sequence[bool] | NDArray[np.bool_]


@dataclass
class ArcGraph:
    """``arcs`` (vertices; a closed arc without repeating its first), which arcs are ``closed``
    (smoothed round), and per curve its ``uses``: the arcs it runs along, in order, each with
    ``True`` when forward; ``None`` for a curve outside the graph (it is smoothed alone). ``native``
    is the core's graph (``_native.Borders``), which rebuilds the curves."""

    arcs: list[Points]
    closed: NDArray[np.bool_]
    uses: list[list[tuple[int, bool]] | None]
    native: _native.Borders | None = None

    def shares(self) -> bool:
        """Whether any arc is run along by two curves or any curve runs along two arcs."""
        counts = np.zeros(len(self.arcs), dtype=np.int64)
        for uses in self.uses:
            if uses is None:
                continue
            if len(uses) > 1:
                return True
            for arc, _ in uses:
                counts[arc] += 1
        return bool((counts > 1).any())

    def curves(self, coords: Points, offsets: NDArray[np.int64], closed: Flags) -> list[Points | None]:
        """Every curve rebuilt from the smoothed arcs (ragged ``coords`` cut by ``offsets``), None
        where it is outside the graph: arcs end to end, each junction once; a closed curve does not
        repeat its first point."""
        if self.native is None:
            return [None] * len(self.uses)
        points, cuts = self.native.rebuild(
            np.ascontiguousarray(coords, dtype=np.float64),
            np.asarray(offsets, dtype=np.int64),
            np.asarray(closed, dtype=bool),
        )
        return [None if self.uses[i] is None else points[cuts[i] : cuts[i + 1]] for i in range(len(self.uses))]


def shared_graph(
    curves: Sequence[Points], closed: Flags, topology: bool, snap: float | None
) -> tuple[ArcGraph, list[Points]] | None:
    """The arc graph of a collection whose borders are to stay shared (``topology``), and the curves as
    it sees them; None when no border is shared (each curve then goes alone): one curve, a non-finite
    point, or a graph in which nothing is shared."""
    if not topology or len(curves) < 2 or not all(np.isfinite(c).all() for c in curves):
        return None
    graph, seen = build(curves, closed, snap)
    return (graph, seen) if graph.shares() else None


def corner_positions(
    graph: ArcGraph, curves: Sequence[Points], corners: Sequence[int] | None
) -> list[list[int] | None]:
    """``corners`` (vertex indices of every curve) as positions on the arcs: an arc vertex is a corner
    where it is one of a curve that runs along the arc."""
    marked: set[tuple[float, float]] = set()
    for points in curves:
        for index in corners or ():
            if 0 <= index < len(points):
                marked.add((float(points[index][0]), float(points[index][1])))
    out: list[list[int] | None] = []
    for arc in graph.arcs:
        hits = [k for k, (x, y) in enumerate(arc.tolist()) if (x, y) in marked]
        out.append(hits or None)
    return out


def build(curves: Sequence[Points], closed: Flags, snap: float | None = None) -> tuple[ArcGraph, list[Points]]:
    """The arc graph of ``curves`` (closed ones without their repeated first point), and the curves
    as the graph sees them (rounded to the grid of ``snap`` when it is given, repeats then dropped)."""
    curves = [np.asarray(c, dtype=np.float64).reshape(-1, 2) for c in curves]
    flags = np.asarray(closed, dtype=bool)
    if snap is not None:
        curves = [_snapped(c, snap, bool(flags[i])) for i, c in enumerate(curves)]
    if not curves:
        return ArcGraph([], np.zeros(0, dtype=bool), []), curves
    coords = np.ascontiguousarray(np.concatenate(curves))
    offsets = np.concatenate([[0], np.cumsum([len(c) for c in curves])]).astype(np.int64)
    native = _native.Borders(coords, offsets, flags)
    arc_coords, arc_offsets, loops = native.coords, native.offsets, native.closed
    arcs = [arc_coords[arc_offsets[k] : arc_offsets[k + 1]] for k in range(len(loops))]
    uses: list[list[tuple[int, bool]] | None] = []
    used, ways, use_offsets, in_graph = (
        native.use_borders.tolist(),
        native.use_forward.tolist(),
        native.use_offsets,
        native.in_graph,
    )
    for i in range(len(curves)):
        lo, hi = int(use_offsets[i]), int(use_offsets[i + 1])
        uses.append(list(zip(used[lo:hi], ways[lo:hi])) if in_graph[i] else None)
    return ArcGraph(arcs, loops, uses, native), curves


def _snapped(points: Points, snap: float, is_closed: bool) -> Points:
    """``points`` rounded to the grid of ``snap``, a point equal to the one before it dropped (and a
    closed curve's last points equal to its first)."""
    if not len(points):
        return points
    rounded = np.round(points / snap) * snap
    keep = np.concatenate([[True], (np.diff(rounded, axis=0) != 0).any(axis=1)])
    rounded = rounded[keep]
    if is_closed:
        while len(rounded) > 1 and (rounded[-1] == rounded[0]).all():
            rounded = rounded[:-1]
    return np.ascontiguousarray(rounded)
