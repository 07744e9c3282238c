"""Arc splines: a curve as line segments and circular arcs, tangent-continuous at every joint but
kept corners, for machines and CAD programs that take arcs (docs/arcs.md).

``fit`` turns any polyline into one, within a tolerance of its points (the core's biarcs merged
greedily); ``limit`` fits a scheme's limit curve itself, refining as far as the tolerance needs:

>>> import circlecut
>>> spline = circlecut.subdivide([[1, 1], [-1, 1], [-1, -1], [1, -1]], "lian4", arcs=True, tolerance=1e-6)
>>> spline
<ArcSpline: 2 arcs, 0 segments, closed>
>>> spline.radii.round(12).tolist()
[1.0, 1.0]
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _native, bordergraph
from ._checks import as_flag, as_points, as_positive, shown
from .corners import corner_indices, is_one_point, pieces
from .errors import InputError, relabel
from .options import Options

Progress = Callable[[int, int], None]

#: The share of an arc spline's tolerance left for writing it (the core's ``WRITTEN_SHARE``): a
#: writer that moves the path by at most this much of the tolerance keeps the curve within it.
WRITTEN_SHARE = float(_native.thresholds()["WRITTEN_SHARE"])


class ArcSpline:
    """Segments and arcs one after another, each starting where the one before ends.

    ``pieces`` is an ``(m, 7)`` array, per piece ``x0, y0, x1, y1, cx, cy, sweep``: its start, its end,
    the centre of an arc and its sweep in radians (positive counter-clockwise); a segment has a NaN
    centre and sweep 0. ``corners`` are the joints (indices of pieces starting there) where the tangent
    may jump, the kept corners; everywhere else it is continuous.

    Parameters
    ----------
    pieces : array_like, shape (m, 7)
        The pieces, as above.
    closed : bool
        Whether the last piece ends where the first starts.
    corners : tuple of int, default ()
        The pieces that start at a kept corner.

    Examples
    --------
    >>> import numpy as np, circlecut
    >>> half = circlecut.ArcSpline([[1, 0, -1, 0, 0, 0, np.pi], [-1, 0, 1, 0, np.nan, np.nan, 0]], closed=True)
    >>> half
    <ArcSpline: 1 arcs, 1 segments, closed>
    >>> round(half.length(), 6)
    5.141593
    """

    __slots__ = ("closed", "corners", "pieces")

    def __init__(self, pieces: NDArray[np.float64], closed: bool, corners: tuple[int, ...] = ()):
        self.pieces = np.asarray(pieces, dtype=np.float64).reshape(-1, 7)
        self.closed = bool(closed)
        self.corners = tuple(corners)

    def __len__(self) -> int:
        return len(self.pieces)

    def __repr__(self) -> str:
        arcs = int(self.is_arc.sum())
        return f"<ArcSpline: {arcs} arcs, {len(self) - arcs} segments, {'closed' if self.closed else 'open'}>"

    @property
    def starts(self) -> NDArray[np.float64]:
        """Where each piece starts, ``(m, 2)``."""
        return self.pieces[:, 0:2]

    @property
    def ends(self) -> NDArray[np.float64]:
        """Where each piece ends, ``(m, 2)``."""
        return self.pieces[:, 2:4]

    @property
    def centres(self) -> NDArray[np.float64]:
        """Each arc's centre, ``(m, 2)``; NaN for a segment."""
        return self.pieces[:, 4:6]

    @property
    def sweeps(self) -> NDArray[np.float64]:
        """Each arc's sweep in radians, positive counter-clockwise; 0 for a segment."""
        return self.pieces[:, 6]

    @property
    def is_arc(self) -> NDArray[np.bool_]:
        """Which pieces are arcs."""
        return np.asarray(self.sweeps != 0)

    @property
    def radii(self) -> NDArray[np.float64]:
        """Each arc's radius; NaN for a segment."""
        return np.where(self.is_arc, np.hypot(*(self.starts - self.centres).T), np.nan)

    @property
    def bulges(self) -> NDArray[np.float64]:
        """DXF's bulge of each piece, ``tan(sweep / 4)``: 0 for a segment."""
        return np.tan(self.sweeps / 4)

    def midpoints(self) -> NDArray[np.float64]:
        """The point halfway along each piece.

        Returns
        -------
        ndarray, shape (m, 2)
            What WKT's CIRCULARSTRING names an arc by.

        Examples
        --------
        >>> import numpy as np, circlecut
        >>> (circlecut.ArcSpline([[1, 0, -1, 0, 0, 0, np.pi]], closed=False).midpoints().round(12) + 0.0).tolist()
        [[0.0, 1.0]]
        """
        return self._along(np.full(len(self), 0.5))

    def _along(self, t: NDArray[np.float64]) -> NDArray[np.float64]:
        r = self.starts - np.nan_to_num(self.centres)
        angle = self.sweeps * t
        c, s = np.cos(angle), np.sin(angle)
        on_arc = np.nan_to_num(self.centres) + np.column_stack([r[:, 0] * c - r[:, 1] * s, r[:, 0] * s + r[:, 1] * c])
        on_line = self.starts + (self.ends - self.starts) * t[:, None]
        return np.where(self.is_arc[:, None], on_arc, on_line)

    def piece_lengths(self) -> NDArray[np.float64]:
        """The length of each piece.

        Returns
        -------
        ndarray, shape (m,)
            Radius times sweep for an arc, the chord for a segment.

        Examples
        --------
        >>> import numpy as np, circlecut
        >>> half = circlecut.ArcSpline([[1, 0, -1, 0, 0, 0, np.pi], [-1, 0, 1, 0, np.nan, np.nan, 0]], closed=True)
        >>> (half.piece_lengths() / [np.pi, 1]).tolist()
        [1.0, 2.0]
        """
        chords = np.hypot(*(self.ends - self.starts).T)
        return np.where(self.is_arc, np.nan_to_num(self.radii) * np.abs(self.sweeps), chords)

    def length(self) -> float:
        """The spline's length.

        Returns
        -------
        float
            The sum of ``piece_lengths()``.

        Examples
        --------
        >>> import numpy as np, circlecut
        >>> circlecut.ArcSpline([[1, 0, -1, 0, 0, 0, np.pi]], closed=False).length() == np.pi
        True
        """
        return float(self.piece_lengths().sum())

    def sample(self, max_angle: float = math.radians(1), max_step: float | None = None) -> NDArray[np.float64]:
        """A polyline through the spline.

        A piece gives the same points whichever way it is run (each is evaluated from the smaller
        of its ends), so curves that share pieces (``limit_collection``) share their samples exactly.

        Parameters
        ----------
        max_angle : float, default one degree
            Every piece is cut into parts turning by at most this many radians.
        max_step : float, optional
            And no longer than this.

        Returns
        -------
        ndarray, shape (N, 2)
            The points; closed, the start is not repeated.

        Examples
        --------
        >>> import numpy as np, circlecut
        >>> half = circlecut.ArcSpline([[1, 0, -1, 0, 0, 0, np.pi]], closed=False)
        >>> (half.sample(max_angle=np.pi / 2).round(12) + 0.0).tolist()
        [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]]
        """
        out = []
        lengths = self.piece_lengths()
        for k in range(len(self)):
            parts = max(1, math.ceil(abs(self.sweeps[k]) / max_angle))
            if max_step is not None:
                parts = max(parts, math.ceil(lengths[k] / max_step))
            piece = self.pieces[k : k + 1]
            steps = np.arange(1, parts)
            if tuple(piece[0, 2:4]) < tuple(piece[0, 0:2]):
                piece, steps = ArcSpline(piece, False).reversed().pieces, parts - steps
            inner = ArcSpline(np.repeat(piece, len(steps), 0), False)._along(steps / parts)
            out.append(np.vstack([self.starts[k : k + 1], inner]))
        if not self.closed and len(self):
            out.append(self.ends[-1:])
        return np.vstack(out) if out else np.zeros((0, 2))

    def distance(self, points: ArrayLike) -> NDArray[np.float64]:
        """The distance from each point to the spline.

        Parameters
        ----------
        points : array_like, shape (n, 2)
            The points.

        Returns
        -------
        ndarray, shape (n,)
            Each point's distance to the nearest piece.

        Examples
        --------
        >>> import numpy as np, circlecut
        >>> half = circlecut.ArcSpline([[1, 0, -1, 0, 0, 0, np.pi]], closed=False)
        >>> half.distance([[0, 0], [0, 3]]).tolist()
        [1.0, 2.0]
        """
        p = as_points(points)
        best = np.full(len(p), np.inf)
        for k in range(len(self)):
            a, b = self.starts[k], self.ends[k]
            if self.is_arc[k]:
                c, sweep = self.centres[k], self.sweeps[k]
                r, q = a - c, p - c
                angle = np.arctan2(r[0] * q[:, 1] - r[1] * q[:, 0], q @ r) * np.sign(sweep)
                angle = np.where(angle < 0, angle + 2 * math.pi, angle)
                radius = math.hypot(*r)
                on = np.abs(np.hypot(*q.T) - radius)
                ends = np.minimum(np.hypot(*(p - a).T), np.hypot(*(p - b).T))
                d = np.where(angle <= abs(sweep), on, ends)
            else:
                e = b - a
                ee = float(e @ e)
                t = np.clip(((p - a) @ e) / ee, 0, 1) if ee > 0 else np.zeros(len(p))
                d = np.hypot(*(p - (a + t[:, None] * e)).T)
            best = np.minimum(best, d)
        return best

    def reversed(self) -> ArcSpline:
        """The same spline run the other way.

        Returns
        -------
        ArcSpline
            The pieces in reverse order, each from its end to its start (an arc's sweep negated); the
            same coordinates, so two curves that share it share it exactly.

        Examples
        --------
        >>> import numpy as np, circlecut
        >>> circlecut.ArcSpline([[1, 0, -1, 0, 0, 0, np.pi]], closed=False).reversed().pieces.tolist()
        [[-1.0, 0.0, 1.0, 0.0, 0.0, 0.0, -3.141592653589793]]
        """
        flipped = self.pieces[::-1][:, [2, 3, 0, 1, 4, 5, 6]].copy()
        flipped[:, 6] = -flipped[:, 6]
        count = len(self)
        corners = sorted({(count - c) % count if self.closed else count - c for c in self.corners} - {count})
        return ArcSpline(flipped, self.closed, tuple(corners))

    def tangent_jumps(self) -> NDArray[np.float64]:
        """How much the direction turns at every joint.

        Returns
        -------
        ndarray
            The angle (radians) between the tangents either side of every joint (closed: the closing
            one too), in order of the pieces that start there; 0 where the spline is smooth.

        Examples
        --------
        >>> import numpy as np, circlecut
        >>> half = circlecut.ArcSpline([[1, 0, -1, 0, 0, 0, np.pi], [-1, 0, 1, 0, np.nan, np.nan, 0]], closed=True)
        >>> (half.tangent_jumps() / np.pi).round(12).tolist()  # two right angles
        [0.5, 0.5]
        """
        ends, starts = _end_tangents(self), _start_tangents(self)
        following = np.roll(starts, -1, 0)
        count = len(self) if self.closed else len(self) - 1
        a, b = ends[:count], following[:count]
        return np.asarray(np.abs(np.arctan2(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0], (a * b).sum(1))), dtype=np.float64)


def _start_tangents(spline: ArcSpline) -> NDArray[np.float64]:
    return _tangents_at(spline, spline.starts)


def _end_tangents(spline: ArcSpline) -> NDArray[np.float64]:
    return _tangents_at(spline, spline.ends)


def _tangents_at(spline: ArcSpline, at: NDArray[np.float64]) -> NDArray[np.float64]:
    chord = spline.ends - spline.starts
    line = chord / np.maximum(np.hypot(*chord.T), 1e-300)[:, None]
    r = at - np.nan_to_num(spline.centres)
    left = np.column_stack([-r[:, 1], r[:, 0]]) / np.maximum(np.hypot(*r.T), 1e-300)[:, None]
    arc = left * np.sign(spline.sweeps)[:, None]
    return np.asarray(np.where(spline.is_arc[:, None], arc, line), dtype=np.float64)


def fit(points: ArrayLike, tolerance: float, closed: bool = True, tangents: ArrayLike | None = None) -> ArcSpline:
    """An arc spline through a polyline: tangent-continuous, within ``tolerance`` of every point.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        The polyline; its pieces join at some of these points.
    tolerance : float
        Every point lies within this distance of the spline.
    closed : bool, default True
        A closed polygon, or an open polyline.
    tangents : array_like, shape (n, 2), optional
        One unit vector per point: the direction the spline takes there. By default that of the
        circle through each point and its neighbours.

    Returns
    -------
    ArcSpline
        The arcs and segments.

    Raises
    ------
    InputError
        Bad points, a tangent array of another length (``BufferLengthError``), coordinates whose
        arcs overflow float64.

    Examples
    --------
    >>> import numpy as np, circlecut
    >>> t = np.linspace(0, np.pi, 9)
    >>> circlecut.arcs.fit(np.c_[np.cos(t), np.sin(t)], 1e-9, closed=False)
    <ArcSpline: 1 arcs, 0 segments, open>
    """
    p = as_points(points)
    given = None if tangents is None else np.ascontiguousarray(as_points(tangents))
    if isinstance(tolerance, (bool, np.bool_)) or not isinstance(tolerance, numbers.Real):
        raise InputError(f"tolerance must be a finite number > 0, got {shown(tolerance)}")
    # A number out of range is refused by the core, in its words.
    return ArcSpline(_fitted(p, float(tolerance), as_flag("closed", closed), given), bool(closed))


def _fitted(
    points: NDArray[np.float64], tolerance: float, closed: bool, tangents: NDArray[np.float64] | None
) -> NDArray[np.float64]:
    """The core's arc pieces, refused when their centres or radii overflow float64 (a curve whose
    points span more than about 1e308)."""
    return _finite(_native.fit_arcs(points, tolerance, closed, tangents), points)


def _finite(pieces: NDArray[np.float64], points: NDArray[np.float64]) -> NDArray[np.float64]:
    ends_and_sweeps, centres = pieces[:, [0, 1, 2, 3, 6]], pieces[:, 4:6]
    segment = np.isnan(centres).all(axis=1) & (pieces[:, 6] == 0)  # a segment's centre is NaN
    if not (np.isfinite(ends_and_sweeps).all() and (np.isfinite(centres).all(axis=1) | segment).all()):
        largest = float(np.abs(points).max()) if len(points) else 0.0
        raise InputError(
            f"the arcs of a curve with coordinates as large as {largest:g} overflow float64: scale it down first"
        )
    return pieces


def limit(chosen: Any, points: ArrayLike, closed: bool, options: Options) -> ArcSpline:
    """The arc spline within ``options.tolerance`` of ``chosen``'s limit curve of ``points``: a level
    within half of it of the limit (as ``tolerance`` alone chooses it, with a bound on that distance),
    and the arcs within the rest of the tolerance of points on that level's curve. A corner cutter that
    keeps incircles (lian4) gives the points where each edge touches the circle of its corners, with
    the edges' directions; every other scheme its level's points, with the tangents of the circles
    through them and their neighbours.
    Kept corners (``keep_corners``, ``corners``) are joints where the tangent may jump."""
    if options.tolerance is None:
        raise InputError("arcs need a tolerance: the distance the arcs may keep from the limit curve")
    tolerance = as_positive("tolerance", options.tolerance)
    p = as_points(points)
    found: Any = []
    if (options.keep_corners is not None or options.corners is not None) and len(p) and np.isfinite(p).all():
        found = corner_indices(p, closed, options.keep_corners, options.corners)
    if len(found) == 0:
        return _fit_limit(chosen, p, closed, options.keep_ends, options, tolerance)
    parts: list[NDArray[np.float64]] = []
    corners: list[int] = []
    for piece in pieces(p, closed, np.asarray(found)):
        corners.append(sum(len(part) for part in parts))
        if is_one_point(piece):
            continue
        parts.append(_fit_limit(chosen, piece, False, True, options, tolerance).pieces)
    joined = np.vstack(parts) if parts else np.zeros((0, 7))
    return ArcSpline(joined, closed, tuple(c for c in corners if c < len(joined)))


def limit_collection(
    chosen: Any,
    curves: Sequence[ArrayLike],
    closed: Sequence[bool],
    options: Options,
    *,
    shared: bool = True,
    labels: Sequence[str | None] | None = None,
    progress: Progress | None = None,
) -> list[ArcSpline]:
    """Every curve's limit arc spline (``limit``), as one collection: when ``shared`` (a map) and
    ``options.topology``, every border two or more curves run along is fitted once (``bordergraph``, as
    ``smooth_collection`` smooths it once) and each curve is made of those splines, forward or
    reversed, so neighbours share exactly the same arcs. Where a curve passes from one border to
    the next (a node of the graph) the tangent may jump: the joint is one of its ``corners``.
    Errors name a curve by its label (``labels``, default ``curve N``)."""

    def name(i: int) -> str:
        return (labels[i] if labels is not None else None) or f"curve {i}"

    listed = []
    for i, c in enumerate(curves):
        try:
            listed.append(as_points(c))
        except InputError as exc:
            raise relabel(exc, name(i), curve=i) from None
    arrays: Sequence[NDArray[np.float64]] = listed
    flags = np.array([bool(c) for c in closed], dtype=bool)
    done = 0
    total = len(arrays)
    out: list[ArcSpline | None] = [None] * len(arrays)
    found = bordergraph.shared_graph(arrays, flags, shared and options.topology, options.snap)
    if found is not None:
        graph, seen = found
        positions = bordergraph.corner_positions(graph, arrays, options.corners)
        runs = {border: i for i in reversed(range(len(graph.uses))) for border, _ in graph.uses[i] or ()}
        fitted = []
        for k, border in enumerate(graph.borders):
            hits = positions[k]
            border_options = options.with_(keep_ends=True, corners=tuple(hits) if hits else None)
            try:
                fitted.append(limit(chosen, border, bool(graph.closed[k]), border_options))
            except InputError as exc:
                raise relabel(exc, f"{name(runs.get(k, 0))} (border {k})", runs.get(k)) from None
        for i, uses in enumerate(graph.uses):
            if uses is not None:
                out[i] = _joined([fitted[a] if forward else fitted[a].reversed() for a, forward in uses], flags[i])
                done += 1
                if progress is not None:
                    progress(done, total)
        arrays = seen
    for i, points in enumerate(arrays):
        if out[i] is None and len(points) == 0:
            out[i] = ArcSpline(np.zeros((0, 7)), bool(flags[i]))
        elif out[i] is None:
            try:
                out[i] = limit(chosen, points, bool(flags[i]), options)
            except InputError as exc:
                raise relabel(exc, name(i), curve=i) from None
            done += 1
            if progress is not None:
                progress(done, total)
    return [spline if spline is not None else ArcSpline(np.zeros((0, 7)), False) for spline in out]


def _joined(parts: Sequence[ArcSpline], closed: bool) -> ArcSpline:
    """Splines end to end; each junction is a corner (a closed curve's closing one too, unless it is
    one closed spline)."""
    if len(parts) == 1 and parts[0].closed:
        return ArcSpline(parts[0].pieces, closed, parts[0].corners)
    pieces: list[NDArray[np.float64]] = []
    corners: list[int] = []
    start = 0
    for part in parts:
        if start or closed:
            corners.append(start)
        corners.extend(start + c for c in part.corners if c)
        pieces.append(part.pieces)
        start += len(part)
    joined = np.vstack(pieces) if pieces else np.zeros((0, 7))
    return ArcSpline(joined, closed, tuple(sorted({c for c in corners if c < len(joined)})))


def _through(chosen: Any, level: int) -> str:
    """The points of a level its arcs pass through (``circlecut::arcs::Through``): a curve within
    the tolerance as it is (level 0), its own points (through points on its edges, the arcs of a
    narrow polygon between two of a map's borders could take the same line)."""
    if chosen._layout.carries_normals or level == 0:
        return "points"  # its levels lie on the circles it keeps
    return "touch_points" if chosen.preserves == "incircle" else "midpoints"


def _fit_limit(
    chosen: Any, points: NDArray[np.float64], closed: bool, keep_ends: bool, options: Options, tolerance: float
) -> ArcSpline:
    # The level and the arcs share all of the tolerance but the share left for writing them: the
    # level is within its bound (at most half of that) of the limit, the arcs take the rest.
    goal = tolerance * (1 - WRITTEN_SHARE)
    request = options.with_(levels=None, tolerance=goal).request(keep_ends, thin=False)
    offsets = np.array([0, len(points)], dtype=np.int64)
    flags = np.array([closed])
    curve, _, levels, bounds, _ = chosen._smooth(np.ascontiguousarray(points), offsets, flags, request)
    room = goal - float(bounds[0])
    found, _ = _native.fit_level(curve, closed, keep_ends, room, _through(chosen, int(levels[0])))
    pieces = _finite(found, curve)
    if keep_ends and not closed and len(pieces):
        # The kept ends are the polygon's own, not their rounding through the level's arithmetic:
        # curves that meet there (a map's borders at a node) then meet exactly.
        pieces[0, 0:2], pieces[-1, 2:4] = points[0], points[-1]
    return ArcSpline(pieces, closed)


__all__ = ["ArcSpline", "fit", "limit", "limit_collection"]
