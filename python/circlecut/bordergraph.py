"""The border graph of a collection of curves, so that shared borders stay shared (docs/topology.md).

The core builds it (``circlecut::borders``) by matching vertices exactly: *nodes* are the points where curves
stop running together (a line's ends; a vertex whose neighbours differ between the curves through
it), and *borders* are the pieces of the curves between nodes, each read once. Each curve is then the
sequence of borders it runs along, each forward or backward. A ring with no node at all is one closed
border, shared whole by the polygons it bounds (an island and the lake around it, say).

Vertices count as shared when they are exactly equal, after rounding them to a grid of ``snap`` when
one is given. Each border runs in a canonical direction that depends on its points alone, so that
a map cut into parts (``integrations.dask``) smooths a border two parts hold to the same points in
both: each part says what it sees of its vertices (``summary``), the summaries are merged by
vertex (``_native.merge_summaries``, any split of the vertices apart), and each part builds its
graph ``Known`` what the others see. A ring that shares nothing is its own loop, from its own first
point, and smooths exactly as it does alone.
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


@dataclass(frozen=True)
class Known:
    """What the other parts of a map say of one part's vertices: those that are ``junctions`` of the
    whole map, those more than one curve of it runs through (``shared``), each ``(k, 2)``, whether
    the whole map shares any vertex (``map_shares``: its curves then go through the graph, as they
    would on one machine), the other parts' segments that may meet the part's (``nearby``,
    ``(m, 4)``), and whether the whole map has a vertex in common between curves (``noded``: it is
    then noded where they meet)."""

    junctions: Points
    shared: Points
    map_shares: bool
    nearby: Points
    noded: bool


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
        """Whether any vertex is run through more than once (by two curves, or twice by one)."""
        return self.native is not None and self.native.touches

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
    curves: Sequence[Points], closed: Flags, topology: bool, snap: float | None, known: Known | None = None
) -> tuple[BorderGraph, Ragged] | None:
    """The border graph of a collection whose borders are to stay shared (``topology``), and the curves as
    it sees them; None when no border is shared (each curve then goes alone): one curve, a non-finite
    point, or a graph in which nothing is shared. For a part of a map, what the other parts say
    (``known``) decides whether anything is shared."""
    if not topology or len(curves) < (2 if known is None else 1):
        return None
    ragged = Ragged.of(curves)
    if not np.isfinite(ragged.coords).all():
        return None
    graph, seen = build(ragged, closed, snap, known)
    shares = graph.shares() if known is None else known.map_shares
    return (graph, seen) if shares else None


def graph_input(curves: Sequence[Points], closed: Flags, snap: float | None) -> tuple[Ragged, NDArray[np.bool_]]:
    """The curves as ``build`` gives them to the core (rounded to the grid of ``snap``), and which are
    closed: what ``summary``, ``segments`` and ``shares_a_vertex`` take."""
    flags = np.asarray(closed, dtype=bool)
    return Ragged.of(_snapped_all(curves, flags, snap)), flags


def summary(curves: Ragged, closed: NDArray[np.bool_], nearby: Points, noded: bool) -> _native.VertexSummary | None:
    """What one part of a map (``graph_input``) says of its vertices, noded (when the whole map is)
    where the other parts' ``nearby`` segments meet them; None when a point is not finite (the
    part's smoothing then names it)."""
    if not np.isfinite(curves.coords).all() or not np.isfinite(nearby).all():
        return None
    return _native.vertex_summary(curves.coords, curves.offsets, closed, nearby, noded)


def shares_a_vertex(curves: Ragged, nearby: Points) -> bool:
    """Whether one part of a map (``graph_input``) has a vertex twice, or one that ends another
    part's ``nearby`` segment (the whole map is noded when any part does)."""
    finite = np.isfinite(nearby).all(axis=1)
    return _native.shares_a_vertex(curves.coords, np.ascontiguousarray(nearby[finite]))


def segments(curves: Ragged, closed: NDArray[np.bool_]) -> Points:
    """Every segment of one part of a map (``graph_input``), ``(n, 4)``: ``x0, y0, x1, y1`` (a
    closed curve's last to its first too)."""
    coords, cuts = curves.coords, np.asarray(curves.offsets, dtype=np.int64)
    if not len(coords):
        return np.zeros((0, 4))
    after = np.arange(1, len(coords) + 1)
    lengths = np.diff(cuts)
    after[cuts[1:][lengths > 0] - 1] = cuts[:-1][lengths > 0]  # a curve's last point goes on to its first
    keep = np.ones(len(coords), dtype=bool)
    keep[cuts[1:][(lengths > 0) & ~closed] - 1] = False  # an open curve's last point starts nothing
    start, end = coords[keep], coords[after[keep] % len(coords)]
    # Column by column: a reduction along rows of two is many times slower in numpy.
    moving = (start[:, 0] != end[:, 0]) | (start[:, 1] != end[:, 1])
    pairs = np.empty((int(moving.sum()), 4))
    pairs[:, :2], pairs[:, 2:] = start[moving], end[moving]
    return pairs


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


def build(
    curves: Sequence[Points], closed: Flags, snap: float | None = None, known: Known | None = None
) -> tuple[BorderGraph, Ragged]:
    """The border graph of ``curves`` (closed ones without their repeated first point), and the curves
    as the graph sees them (rounded to the grid of ``snap`` when it is given, repeats then dropped);
    of one part of a map, given what the others say (``known``)."""
    ragged, flags = graph_input(curves, closed, snap)
    if not len(ragged):
        return BorderGraph(Ragged.of([]), np.zeros(0, dtype=bool)), ragged
    native = (
        _native.Borders(ragged.coords, ragged.offsets, flags)
        if known is None
        else _native.Borders(
            ragged.coords, ragged.offsets, flags, known.junctions, known.shared, known.nearby, known.noded
        )
    )
    return BorderGraph(Ragged(native.coords, native.offsets), native.closed, native), ragged


def _snapped_all(curves: Sequence[Points], flags: NDArray[np.bool_], snap: float | None) -> Sequence[Points]:
    if snap is None:
        return curves
    return [
        _snapped(np.asarray(c, dtype=np.float64).reshape(-1, 2), snap, bool(flags[i])) for i, c in enumerate(curves)
    ]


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
