"""The arc graph of a collection of curves, so that shared borders stay shared (docs/topology.md).

GEOS (through shapely 2, the optional extra ``circlecut[geo]``) nodes and dissolves the linework of
every ring and line: ``union_all`` splits it wherever lines meet, cross or stop running together, and
merges what two curves share into one line; ``line_merge`` then joins the pieces between the *nodes*
(points where three or more pieces meet, or where a line ends) into *arcs*. Each curve is then the
sequence of arcs it runs along, each forward or backward. A ring with no node at all is one closed
arc, shared whole by the polygons it bounds (an island and the lake around it, say).

Vertices count as shared when they are exactly equal, after rounding them to a grid of ``snap`` when
one is given. A vertex of one ring lying on an edge of another (a T-junction) becomes a node of both.
Each arc's vertices come from the first curve that runs along it, in that curve's direction, so a
curve that shares nothing is its own arc, and smooths exactly as it does alone.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._native import tolerances
from .errors import MissingDependencyError

#: How far (relative to an edge's length) a node GEOS put inside that edge may lie off it.
NODE_ON_EDGE: float = tolerances()["NODE_ON_EDGE"]

Points = NDArray[np.float64]
#: One flag per curve (closed or not).
Flags = Sequence[bool] | NDArray[np.bool_]


@dataclass
class ArcGraph:
    """``arcs`` (vertices; a closed arc without repeating its first), which arcs are ``closed``
    (smoothed round), and per curve its ``uses``: the arcs it runs along, in order, each with
    ``True`` when forward; ``None`` for a curve outside the graph (it is smoothed alone)."""

    arcs: list[Points]
    closed: NDArray[np.bool_]
    uses: list[list[tuple[int, bool]] | None]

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

    def curves(self, smoothed: Sequence[Points], closed: Flags) -> list[Points | None]:
        """Every curve rebuilt from its smoothed arcs (None where it is outside the graph): arcs end
        to end, each junction once; a closed curve does not repeat its first point."""
        out: list[Points | None] = []
        for uses, is_closed in zip(self.uses, closed):
            if uses is None:
                out.append(None)
                continue
            pieces: list[Points] = []
            for arc, forward in uses:
                points = smoothed[arc] if forward else smoothed[arc][::-1]
                pieces.append(points if self.closed[arc] or not pieces else points[1:])
            curve = np.vstack(pieces) if pieces else np.zeros((0, 2))
            if is_closed and not (len(uses) == 1 and self.closed[uses[0][0]]):
                curve = curve[:-1]
            out.append(np.ascontiguousarray(curve))
        return out


def shared_graph(
    curves: Sequence[Points], closed: Flags, topology: bool, snap: float | None
) -> tuple[ArcGraph, list[Points]] | None:
    """The arc graph of a collection whose borders are to stay shared (``topology``), and the curves as
    it sees them; None when no border is shared (each curve then goes alone): one curve, a non-finite
    point, no vertex in common without ``snap``, or a graph in which nothing is shared."""
    if not topology or len(curves) < 2 or not all(np.isfinite(c).all() for c in curves):
        return None
    if snap is None and not shares_vertices(curves, closed):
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


def _shapely() -> Any:
    try:
        import shapely
    except ImportError:
        raise MissingDependencyError(
            "shared borders are found with shapely: pip install 'circlecut[geo]', or smooth each geometry "
            "alone (topology=False, --no-topology)"
        ) from None
    return shapely


def shares_vertices(curves: Sequence[Points], closed: Flags) -> bool:
    """Whether two curves have a vertex in common, or one curve a vertex twice (besides a ring's
    closing one): without that, no border is shared exactly and the graph is not needed."""
    arrays = [np.asarray(c, dtype=np.float64).reshape(-1, 2) for c in curves if len(c)]
    if len(arrays) < 1:
        return False
    every = np.concatenate(arrays)
    flat = np.ascontiguousarray(every).view(np.dtype((np.void, 16))).ravel()
    return len(np.unique(flat)) < len(flat)


def build(curves: Sequence[Points], closed: Flags, snap: float | None = None) -> tuple[ArcGraph, list[Points]]:
    """The arc graph of ``curves`` (closed ones without their repeated first point), and the curves
    as the graph sees them (snapped to the grid when ``snap`` is given)."""
    shapely = _shapely()
    curves = [np.asarray(c, dtype=np.float64).reshape(-1, 2) for c in curves]
    usable = [i for i, c in enumerate(curves) if len(c) >= (3 if closed[i] else 2)]
    rings = [np.vstack([curves[i], curves[i][:1]]) if closed[i] else curves[i] for i in usable]
    lines = (
        shapely.linestrings(np.concatenate(rings), indices=np.repeat(np.arange(len(rings)), [len(r) for r in rings]))
        if rings
        else np.array([], dtype=object)
    )
    if snap is not None and len(lines):
        lines = shapely.set_precision(lines, snap)
        snapped = list(curves)
        for k, i in enumerate(usable):
            coords = shapely.get_coordinates(lines[k])
            snapped[i] = coords[:-1] if closed[i] and len(coords) > 1 else coords
        curves = snapped
        usable = [i for i in usable if len(curves[i]) >= (3 if closed[i] else 2)]
    if not usable:
        return ArcGraph([], np.zeros(0, dtype=bool), [None] * len(curves)), curves
    noded = shapely.line_merge(shapely.union_all(lines))
    parts = shapely.get_parts(noded)
    coords, owner = shapely.get_coordinates(parts, return_index=True)
    starts = np.searchsorted(owner, np.arange(len(parts) + 1))
    geos_arcs = [coords[starts[k] : starts[k + 1]] for k in range(len(parts))]
    return _walk(curves, closed, usable, geos_arcs), curves


def _ids(points: Points) -> tuple[NDArray[np.int64], int, Points]:
    """An integer per distinct point (exact equality), how many there are, and the points by id."""
    flat = np.ascontiguousarray(points).view(np.dtype((np.void, 16))).ravel()
    _, first, inverse = np.unique(flat, return_index=True, return_inverse=True)
    return inverse.astype(np.int64).ravel(), len(first), points[first]


class _Segments:
    """Every arc segment, both ways, sorted by the key ``start · count + end`` of its vertex ids."""

    def __init__(self, arc_ids: list[NDArray[np.int64]], count: int):
        keys, arc, pos, fwd = [], [], [], []
        for a, v in enumerate(arc_ids):
            k = np.arange(len(v) - 1)
            keys += [v[:-1] * count + v[1:], v[1:] * count + v[:-1]]
            arc.append(np.full(2 * len(k), a))
            pos += [k, k]
            fwd += [np.ones(len(k), dtype=bool), np.zeros(len(k), dtype=bool)]
        order = np.argsort(np.concatenate(keys), kind="stable")
        self.keys = np.concatenate(keys)[order]
        self.arc = np.concatenate(arc)[order]
        self.pos = np.concatenate(pos)[order]
        self.fwd = np.concatenate(fwd)[order]
        self.count = count

    def find(self, starts: NDArray[np.int64], ends: NDArray[np.int64]) -> tuple[NDArray[np.int64], NDArray[np.bool_]]:
        wanted = starts * self.count + ends
        at = np.searchsorted(self.keys, wanted)
        found = (at < len(self.keys)) & (self.keys[np.minimum(at, len(self.keys) - 1)] == wanted)
        return at, found

    def leaving(self, start: int) -> range:
        """The rows of the segments that leave vertex ``start``."""
        lo = np.searchsorted(self.keys, start * self.count)
        hi = np.searchsorted(self.keys, (start + 1) * self.count)
        return range(int(lo), int(hi))


def _walk(curves: list[Points], closed: Flags, usable: list[int], geos_arcs: list[Points]) -> ArcGraph:
    """Each usable curve as the GEOS arcs it runs along, and the arcs re-read from the curves."""
    rings = [np.vstack([curves[i], curves[i][:1]]) if closed[i] else curves[i] for i in usable]
    arc_lengths = [len(a) for a in geos_arcs]
    ids, count, where = _ids(np.concatenate(geos_arcs + rings))
    arc_ids = np.split(ids[: sum(arc_lengths)], np.cumsum(arc_lengths)[:-1])
    ring_ids = np.split(ids[sum(arc_lengths) :], np.cumsum([len(r) for r in rings])[:-1])
    segments = _Segments(arc_ids, count)
    ends = np.zeros(count, dtype=np.int64)  # arc ends at each point
    for v in arc_ids:
        ends[v[0]] += 1
        ends[v[-1]] += 1
    loops = np.array([v[0] == v[-1] and ends[v[0]] == 2 for v in arc_ids], dtype=bool)

    uses: list[list[tuple[int, bool]] | None] = [None] * len(curves)
    first_use: dict[int, tuple[int, bool]] = {}  # arc → (curve, forward) whose direction it takes
    for k, i in enumerate(usable):
        rows = _rows(segments, ring_ids[k], where)
        if rows is None:
            continue
        steps = list(zip(segments.arc[rows].tolist(), segments.pos[rows].tolist(), segments.fwd[rows].tolist()))
        walked = _traversals(steps, arc_lengths, loops, bool(closed[i]), ends, segments, rows)
        if walked is None:
            continue
        uses[i] = walked
        for arc, forward in walked:
            first_use.setdefault(arc, (i, forward))
    arcs = _arcs_from_curves(geos_arcs, loops, first_use, uses, curves)
    return ArcGraph(arcs, loops, uses)


def _rows(segments: _Segments, v: NDArray[np.int64], where: Points) -> NDArray[np.int64] | None:
    """The arc segments a curve's segments run along, in order; where GEOS put a node inside one of
    the curve's edges (a T-junction), the arc segments between the edge's ends. None if a segment
    cannot be followed."""
    at, found = segments.find(v[:-1], v[1:])
    if found.all():
        return at
    rows: list[int] = []
    for s in range(len(v) - 1):
        if found[s]:
            rows.append(int(at[s]))
            continue
        path = _along(segments, int(v[s]), int(v[s + 1]), where)
        if path is None:
            return None
        rows.extend(path)
    return np.array(rows, dtype=np.int64)


def _along(segments: _Segments, a: int, b: int, where: Points) -> list[int] | None:
    """The arc segments from vertex ``a`` to vertex ``b`` that lie on the straight edge between them:
    at each node, the segment that reaches ``b``, else the one closest to the edge that moves on."""
    start, goal = where[a], where[b]
    edge = goal - start
    length = float(np.hypot(*edge))
    path: list[int] = []
    current = a
    while current != b and len(path) < 1000:
        here = float((where[current] - start) @ edge) / length
        best: tuple[float, int, int] | None = None
        for row in segments.leaving(current):
            end = int(segments.keys[row] % segments.count)
            if end == b:
                best = (-1.0, row, end)
                break
            step = where[end] - start
            along = float(step @ edge) / length
            off = abs(float(step[0] * edge[1] - step[1] * edge[0])) / length
            if off <= NODE_ON_EDGE * length and here < along <= length and (best is None or off < best[0]):
                best = (off, row, end)
        if best is None:
            return None
        path.append(best[1])
        current = best[2]
    return path if current == b else None


def _traversals(
    steps: list[tuple[int, int, bool]],
    arc_lengths: list[int],
    loops: NDArray[np.bool_],
    is_closed: bool,
    ends: NDArray[np.int64],
    segments: _Segments,
    rows: NDArray[np.int64],
) -> list[tuple[int, bool]] | None:
    """A curve's segments (arc, position, forward) grouped into whole-arc traversals, starting at a
    node for a closed curve. None if a traversal does not run along a whole arc (the curve is then
    smoothed alone)."""
    n = len(steps)
    start = 0
    if is_closed:
        # The vertex each segment leaves, by id.
        leaves = (segments.keys[rows] // segments.count).tolist()
        nodes = [s for s in range(n) if ends[leaves[s]] > 0 and not loops[steps[s][0]]]
        if not nodes:
            arcs = {a for a, _, _ in steps}
            if len(arcs) == 1 and loops[steps[0][0]]:
                return [(steps[0][0], steps[0][2])]
            return None
        start = nodes[0]
    order = [steps[(start + s) % n] for s in range(n)] if is_closed else steps
    uses: list[tuple[int, bool]] = []
    s = 0
    while s < n:
        arc, _, forward = order[s]
        length = arc_lengths[arc] - 1
        expected = list(range(length)) if forward else list(range(length - 1, -1, -1))
        run = [p for a, p, f in order[s : s + length] if a == arc and f == forward]
        if run != expected:
            return None
        uses.append((arc, forward))
        s += length
    return uses


def _arcs_from_curves(
    geos_arcs: list[Points],
    loops: NDArray[np.bool_],
    first_use: dict[int, tuple[int, bool]],
    uses: list[list[tuple[int, bool]] | None],
    curves: list[Points],
) -> list[Points]:
    """Each arc's vertices in the direction of the first curve that runs along it (a loop: that
    curve itself, from its own first point), with every curve's directions counted against them."""
    arcs = []
    for a, points in enumerate(geos_arcs):
        body = points[:-1] if loops[a] else points
        if a not in first_use:
            arcs.append(np.ascontiguousarray(body))
            continue
        i, forward = first_use[a]
        if loops[a]:
            arcs.append(np.ascontiguousarray(curves[i]))
        else:
            arcs.append(np.ascontiguousarray(body if forward else body[::-1]))
    for i, curve_uses in enumerate(uses):
        if curve_uses is not None:
            uses[i] = [(a, f == first_use[a][1]) for a, f in curve_uses]
    return arcs
