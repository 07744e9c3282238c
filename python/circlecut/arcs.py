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
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _native, bordergraph
from ._checks import as_flag, as_points, as_positive, shown
from .corners import corner_indices, is_one_point, pieces
from .errors import CrossingError, InputError, relabel
from .options import Options
from .pipeline import Report
from .ragged import Ragged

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
            What WKT's CIRCULARSTRING names an arc by. Like ``sample``, each is evaluated from the
            smaller of its piece's ends, so a piece run either way gives the same point, bit for bit.

        Examples
        --------
        >>> import numpy as np, circlecut
        >>> (circlecut.ArcSpline([[1, 0, -1, 0, 0, 0, np.pi]], closed=False).midpoints().round(12) + 0.0).tolist()
        [[0.0, 1.0]]
        """
        backward = _runs_backward(self.pieces)
        canonical = self.pieces.copy()
        canonical[backward] = ArcSpline(self.pieces[backward], False).reversed().pieces[::-1]
        start, end, centre, sweep = canonical[:, 0:2], canonical[:, 2:4], canonical[:, 4:6], canonical[:, 6]
        # Without trigonometry (whose last bits differ between numpy builds): an arc turning
        # counter-clockwise passes to the right of its chord, at its radius from the centre.
        chord = end - start
        normal = np.column_stack([-chord[:, 1], chord[:, 0]])
        with np.errstate(invalid="ignore", divide="ignore"):
            unit = normal / np.sqrt((normal * normal).sum(1))[:, None]
            radius = np.sqrt(((start - centre) ** 2).sum(1))
            on_arc = centre - (np.sign(sweep) * radius)[:, None] * unit
        return np.asarray(np.where((sweep != 0)[:, None], on_arc, start + chord * 0.5), dtype=np.float64)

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

    def sample(
        self, max_angle: float = math.radians(1), max_step: float | None = None, tolerance: float | None = None
    ) -> NDArray[np.float64]:
        """A polyline through the spline.

        A piece gives the same points whichever way it is run (each is evaluated from the smaller
        of its ends), so curves that share pieces (``limit_collection``) share their samples exactly.

        Parameters
        ----------
        max_angle : float, default one degree
            Every piece is cut into parts turning by at most this many radians.
        max_step : float, optional
            And no longer than this.
        tolerance : float, optional
            And within this distance of the arc (each part's sagitta at most this).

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
            if tolerance is not None and self.is_arc[k]:
                # A part turning by φ leaves its chord by r (1 − cos(φ / 2)).
                radius = float(np.hypot(*(self.starts[k] - self.centres[k])))
                if radius > tolerance:
                    parts = max(parts, math.ceil(abs(self.sweeps[k]) / (2 * math.acos(1 - tolerance / radius))))
            piece = self.pieces[k : k + 1]
            steps = np.arange(1, parts)
            if _runs_backward(piece)[0]:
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


def _runs_backward(pieces: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Which pieces end before they start, in the order of (x, y): those are evaluated from their
    end, so that a piece gives the same points whichever way a curve runs it."""
    x0, y0, x1, y1 = pieces[:, 0], pieces[:, 1], pieces[:, 2], pieces[:, 3]
    return np.asarray((x1 < x0) | ((x1 == x0) & (y1 < y0)))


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


def limit(chosen: Any, points: ArrayLike, closed: bool, options: Options, held: int = 0) -> ArcSpline:
    """The arc spline within ``options.tolerance`` of ``chosen``'s limit curve of ``points``: a level
    within half of it of the limit (as ``tolerance`` alone chooses it, with a bound on that distance),
    and the arcs within the rest of the tolerance of points on that level's curve. A corner cutter that
    keeps incircles (lian4) gives the points where each edge touches the circle of its corners, with
    the edges' directions; every other scheme its level's points, with the tangents of the circles
    through them and their neighbours.
    Kept corners (``keep_corners``, ``corners``) are joints where the tangent may jump.

    ``held`` (used by ``limit_collection`` to keep a map valid): fitted ``held`` levels below the level
    the tolerance chooses, within ``2^-held`` of the room, and past level 0 the polygon itself."""
    if options.tolerance is None:
        raise InputError("arcs need a tolerance: the distance the arcs may keep from the limit curve")
    tolerance = as_positive("tolerance", options.tolerance)
    p = as_points(points)
    found: Any = []
    if (options.keep_corners is not None or options.corners is not None) and len(p) and np.isfinite(p).all():
        found = corner_indices(p, closed, options.keep_corners, options.corners)
    if len(found) == 0:
        return _fit_limit(chosen, p, closed, options.keep_ends, options, tolerance, held)
    parts: list[NDArray[np.float64]] = []
    corners: list[int] = []
    for piece in pieces(p, closed, np.asarray(found)):
        corners.append(sum(len(part) for part in parts))
        if is_one_point(piece):
            continue
        part = _fit_limit(chosen, piece, False, True, options, tolerance, held)
        corners.extend(corners[-1] + c for c in part.corners if c)
        parts.append(part.pieces)
    stacked = np.vstack(parts) if parts else np.zeros((0, 7))
    return ArcSpline(stacked, closed, tuple(sorted({c for c in corners if c < len(stacked)})))


def limit_collection(
    chosen: Any,
    curves: Sequence[ArrayLike],
    closed: Sequence[bool],
    options: Options,
    *,
    shared: bool = True,
    labels: Sequence[str | None] | None = None,
    groups: Sequence[int] | None = None,
    progress: Progress | None = None,
    report: Report | None = None,
) -> list[ArcSpline]:
    """Every curve's limit arc spline (``limit``), as one collection: when ``shared`` (a map) and
    ``options.topology``, every border two or more curves run along is fitted once (``bordergraph``, as
    ``smooth_collection`` smooths it once) and each curve is made of those splines, forward or
    reversed, so neighbours share exactly the same arcs. Where a curve passes from one border to
    the next (a node of the graph) the tangent may jump: the joint is one of its ``corners``.

    As ``options.on_invalid`` says (default ``"reduce"``), a border or curve whose arcs cross
    themselves or another where the input did not (borders: any other; curves: those of their
    ``groups``, default each only itself) is fitted a level less at a time, in less room, down to its
    polygon itself (``limit``'s ``held``), or the call fails naming it (``"raise"``); the arcs are
    checked as polylines within ``SAMPLE_SHARE`` of the tolerance. ``report`` learns which were held
    back. Errors name a curve by its label (``labels``, default ``curve N``)."""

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
    own = list(range(len(arrays))) if groups is None else [int(g) for g in groups]
    units: list[_Unit] = []
    found = bordergraph.shared_graph(arrays, flags, shared and options.topology, options.snap)
    uses: list[Any] = [None] * len(arrays)
    if found is not None:
        graph, arrays = found
        uses = list(graph.uses)
        positions = bordergraph.corner_positions(graph, arrays, options.corners)
        runs = {border: i for i in reversed(range(len(uses))) for border, _ in uses[i] or ()}
        for k, border in enumerate(graph.borders):
            hits = positions[k]
            units.append(
                _Unit(
                    border,
                    bool(graph.closed[k]),
                    options.with_(keep_ends=True, corners=tuple(hits) if hits else None),
                    f"{name(runs.get(k, 0))} (border {k})",
                    runs.get(k),
                    -1,  # the borders are one planar graph: none may cross another
                )
            )
    alone = {}
    for i, points in enumerate(arrays):
        if uses[i] is None and len(points):
            alone[i] = len(units)
            units.append(_Unit(points, bool(flags[i]), options, name(i), i, own[i]))
    splines = []
    for unit in units:
        try:
            splines.append(limit(chosen, unit.points, unit.closed, unit.options))
        except InputError as exc:
            raise relabel(exc, unit.label, unit.curve) from None
        if progress is not None:
            progress(len(splines), len(units))
    policy = options.on_invalid or "reduce"
    if policy != "keep" and units:
        held = _held_valid(chosen, units, splines, policy, as_positive("tolerance", options.tolerance))
        if report is not None:
            report.held_back += len(held)
            report.held_back_labels.extend(units[k].label for k in held)
    if report is not None:
        report.jobs += len(units)
    out = []
    for i in range(len(arrays)):
        if uses[i] is not None:
            out.append(joined([splines[a] if forward else splines[a].reversed() for a, forward in uses[i]], flags[i]))
        elif i in alone:
            out.append(splines[alone[i]])
        else:
            out.append(ArcSpline(np.zeros((0, 7)), bool(flags[i])))
    return out


def limit_document(
    chosen: Any,
    document: Any,
    options: Options,
    *,
    progress: Progress | None = None,
    report: Report | None = None,
) -> None:
    """Every curve of a document (``circlecut.formats``) as its limit arc spline, in place: each
    ``Curve.arcs`` is set (``limit_collection``: a map's shared borders fitted once, the rings of
    one geometry held valid) and its points become a polyline through the arcs, for the formats
    that write arcs (SVG, DXF, G-code, WKT). The CLI's ``--arcs`` and the QGIS plugin do this."""
    curves = document.curves
    splines = limit_collection(
        chosen,
        [curve.array() for curve in curves],
        [curve.closed for curve in curves],
        options,
        shared=document.shares_borders,
        labels=[curve.where for curve in curves],
        groups=[-2 - i if curve.group is None else curve.group for i, curve in enumerate(curves)],
        progress=progress,
        report=report,
    )
    for curve, spline in zip(curves, splines):
        curve.arcs = spline
        curve.points = spline.sample() if len(spline) else curve.array()


#: The share of the tolerance within which arcs are checked for crossings, as polylines through them.
SAMPLE_SHARE = 0.01


@dataclass
class _Unit:
    """What is fitted once: a border of a map's graph, or a curve alone; its ``group``'s units may
    not cross one another."""

    points: NDArray[np.float64]
    closed: bool
    options: Options
    label: str
    curve: int | None
    group: int


def _stroked(spline: ArcSpline) -> NDArray[np.float64]:
    """The polyline PostGIS makes of the spline (``ST_CurveToLine`` and ``ST_IsValid``: 32 segments
    per quarter circle from each arc's start, at least 2 an arc)."""
    out = []
    step = math.pi / 64
    for k in range(len(spline)):
        out.append(spline.starts[k : k + 1])
        sweep = float(spline.sweeps[k])
        if sweep == 0:
            continue
        increment = step if math.ceil(abs(sweep) / step) >= 2 else abs(sweep) / 2
        angles = np.arange(1, math.ceil(abs(sweep) / increment)) * increment
        angles = angles[angles < abs(sweep)] * math.copysign(1, sweep)
        r = spline.starts[k] - spline.centres[k]
        c, s = np.cos(angles), np.sin(angles)
        out.append(spline.centres[k] + np.column_stack([r[0] * c - r[1] * s, r[0] * s + r[1] * c]))
    if not spline.closed:
        out.append(spline.ends[-1:])
    return np.vstack(out)


def _held_valid(
    chosen: Any, units: Sequence[_Unit], splines: list[ArcSpline], policy: str, tolerance: float
) -> list[int]:
    """Units whose arcs cross where their input did not, fitted again a level less at a time
    (``limit``'s ``held``) until none does (the last step, the polygon itself, is as valid as the
    input); returns them in order. With ``policy == "raise"``, the first is an error."""
    inputs = Ragged.of([u.points for u in units])
    flags = np.array([u.closed for u in units], dtype=bool)
    groups = np.array([u.group for u in units], dtype=np.int64)
    offsets = np.ascontiguousarray(inputs.offsets, dtype=np.int64)
    allowed = {tuple(p) for p in _native.crossings(inputs.coords, offsets, flags, groups).tolist()}

    def fine(spline: ArcSpline) -> NDArray[np.float64]:
        return spline.sample(tolerance=SAMPLE_SHARE * tolerance)

    def backward(spline: ArcSpline) -> NDArray[np.float64]:
        return _stroked(spline.reversed())[::-1]

    count = len(units)
    # The arcs as a polyline within SAMPLE_SHARE of them; and as PostGIS strokes them, either way
    # (neighbours run a shared border in opposite directions), each unit's two strokes being two
    # curves of its group that are not compared with each other. Made again only where a unit changed.
    checks = [(fine,), (_stroked, backward)]
    lines = [
        [stroke(s) if len(s) else u.points for stroke in strokes for s, u in zip(splines, units)] for strokes in checks
    ]

    def found(changed: NDArray[np.bool_] | None = None) -> set[tuple[int, int]]:
        pairs: set[tuple[int, int]] = set()
        for strokes, made_lines in zip(checks, lines):
            if changed is not None:
                for k in np.flatnonzero(changed).tolist():
                    for m, stroke in enumerate(strokes):
                        made_lines[m * count + k] = stroke(splines[k]) if len(splines[k]) else units[k].points
            made = Ragged.of(made_lines)
            many = len(strokes)
            done = _native.crossings(
                made.coords,
                np.ascontiguousarray(made.offsets, dtype=np.int64),
                np.tile(flags, many),
                np.tile(groups, many),
                None if changed is None else np.tile(changed, many),
            )
            for i, j in done.tolist():
                if j - i != count or i >= count:
                    pairs.add((min(i % count, j % count), max(i % count, j % count)))
        return pairs - allowed

    pairs = found()
    stage = [0] * len(units)
    final = [False] * len(units)
    held: set[int] = set()
    while True:
        offending = sorted({k for pair in pairs for k in pair if not final[k]})
        if not offending:
            return sorted(held)
        if policy == "raise":
            i, j = min(pairs)
            other = "itself" if i == j else units[j].label
            raise CrossingError(
                f"its arcs cross {other} where the input did not (on_invalid='reduce' fits them less)",
                curve=units[i].curve,
                label=units[i].label,
                values={"other": other},
            )
        changed = np.zeros(len(units), dtype=bool)
        for k in offending:
            stage[k] += 1
            unit = units[k]
            splines[k] = limit(chosen, unit.points, unit.closed, unit.options, held=stage[k])
            final[k] = not splines[k].is_arc.any() and len(splines[k]) == len(polyline(unit.points, unit.closed))
            changed[k] = True
            held.add(k)
        pairs = {pair for pair in pairs if not (changed[pair[0]] or changed[pair[1]])}
        pairs |= found(changed)


def joined(parts: Sequence[ArcSpline], closed: bool) -> ArcSpline:
    """Splines end to end (each starting where the one before ends); each junction is a corner (a
    closed curve's closing one too, unless it is one closed spline)."""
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
    stacked = np.vstack(pieces) if pieces else np.zeros((0, 7))
    return ArcSpline(stacked, closed, tuple(sorted({c for c in corners if c < len(stacked)})))


def _through(chosen: Any, level: int) -> str:
    """The points of a level its arcs pass through (``circlecut::arcs::Through``): a curve within
    the tolerance as it is (level 0), its own points (through points on its edges, the arcs of a
    narrow polygon between two of a map's borders could take the same line)."""
    if chosen._layout.carries_normals or level == 0:
        return "points"  # its levels lie on the circles it keeps
    return "touch_points" if chosen.preserves == "incircle" else "midpoints"


def _fit_limit(
    chosen: Any,
    points: NDArray[np.float64],
    closed: bool,
    keep_ends: bool,
    options: Options,
    tolerance: float,
    held: int = 0,
) -> ArcSpline:
    # The level and the arcs share all of the tolerance but the share left for writing them: the
    # level is within its bound (at most half of that) of the limit, the arcs take the rest.
    goal = tolerance * (1 - WRITTEN_SHARE)
    request = options.with_(levels=None, tolerance=goal).request(keep_ends, thin=False)
    offsets = np.array([0, len(points)], dtype=np.int64)
    flags = np.array([closed])
    curve, _, levels, bounds, _ = chosen._smooth(np.ascontiguousarray(points), offsets, flags, request)
    level, room = int(levels[0]), goal - float(bounds[0])
    if held:
        level -= held
        if level < 0:
            return polyline(points, closed)
        request = options.with_(levels=level, tolerance=None, max_segment=None).request(keep_ends, thin=False)
        curve = chosen._smooth(np.ascontiguousarray(points), offsets, flags, request)[0]
        room = goal / 2**held
    found, _ = _native.fit_level(curve, closed, keep_ends, room, _through(chosen, level))
    pieces = _finite(found, curve)
    if keep_ends and not closed and len(pieces):
        # The kept ends are the polygon's own, not their rounding through the level's arithmetic:
        # curves that meet there (a map's borders at a node) then meet exactly.
        pieces[0, 0:2], pieces[-1, 2:4] = points[0], points[-1]
    return ArcSpline(pieces, closed)


def polyline(points: ArrayLike, closed: bool) -> ArcSpline:
    """A polyline as an arc spline of segments (repeated points once), every joint a corner.

    Examples
    --------
    >>> import circlecut
    >>> circlecut.arcs.polyline([[0, 0], [1, 0], [1, 0], [1, 1]], closed=True)
    <ArcSpline: 0 arcs, 3 segments, closed>
    """
    p = as_points(points)
    if closed and len(p):
        p = np.vstack([p, p[:1]])
    if len(p):
        p = p[np.concatenate([[True], np.any(p[1:] != p[:-1], axis=1)])]
    pieces = np.column_stack([p[:-1], p[1:], np.full((max(len(p) - 1, 0), 2), np.nan), np.zeros(max(len(p) - 1, 0))])
    count = len(pieces)
    return ArcSpline(pieces, closed and count > 0, tuple(range(0 if closed else 1, count)))


__all__ = ["ArcSpline", "fit", "limit", "limit_collection", "limit_document", "polyline"]
