"""Measuring curves: circles, tangency, curvature and smoothness across levels (numpy only).

Every function takes points as an ``(n, 2)`` array-like and returns plain numbers or arrays, so that
schemes can be compared on the same footing (``compare``) and the paper's claims checked
(``docs/findings.md``, written by ``circlecut findings``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._checks import as_finite_points as as_points
from .errors import InputError
from .subdivision import THRESHOLDS
from .subdivision import scheme as make_scheme

__all__ = [
    "Smoothness",
    "arc_length",
    "compare",
    "curvature",
    "curvature_comb",
    "fit_circle",
    "incircle",
    "radial_deviation",
    "smoothness",
    "tangency_error",
    "turn_sines",
    "turning_angles",
]


def _neighbours(p: np.ndarray, closed: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(previous, vertex, next) for every vertex that has both neighbours."""
    if closed:
        return np.roll(p, 1, 0), p, np.roll(p, -1, 0)
    return p[:-2], p[1:-1], p[2:]


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    return np.asarray(u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0])


def turn_sines(points: ArrayLike, closed: bool = True) -> np.ndarray:
    """Signed sine of the turn at each vertex (interior vertices of an open polygon); 0 next to a
    zero-length edge."""
    prev, mid, nxt = _neighbours(as_points(points), closed)
    u, v = mid - prev, nxt - mid
    lengths = np.hypot(*u.T) * np.hypot(*v.T)
    return np.asarray(np.divide(_cross(u, v), lengths, out=np.zeros(len(mid)), where=lengths > 0))


def turning_angles(points: ArrayLike, closed: bool = True) -> np.ndarray:
    """Unsigned turning angle θ ∈ [0, π] at each vertex (interior vertices of an open polygon)."""
    prev, mid, nxt = _neighbours(as_points(points), closed)
    u, v = mid - prev, nxt - mid
    return np.asarray(np.arctan2(np.abs(_cross(u, v)), np.einsum("ij,ij->i", u, v)))


def arc_length(points: ArrayLike, closed: bool = True) -> np.ndarray:
    """Cumulative length at each vertex, starting at 0 (closed: the closing edge is not included)."""
    p = as_points(points)
    return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(p, axis=0).T))])


def curvature(points: ArrayLike, closed: bool = True) -> np.ndarray:
    """Signed discrete curvature at each vertex: 1/radius of the circle through it and its two
    neighbours, positive for a left turn; 0 where two of the three coincide."""
    prev, mid, nxt = _neighbours(as_points(points), closed)
    a, b, c = np.hypot(*(mid - prev).T), np.hypot(*(nxt - mid).T), np.hypot(*(nxt - prev).T)
    den = a * b * c
    return np.asarray(np.divide(2 * _cross(mid - prev, nxt - mid), den, out=np.zeros(len(mid)), where=den > 0))


def curvature_comb(points: ArrayLike, scale: float = 1.0, closed: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """The curvature comb: ``(bases, tips)``, each tip the vertex moved by ``-scale · κ`` along its
    left normal (outward on a convex left-turning curve), the normal being that of the chord from the
    previous to the next vertex."""
    p = as_points(points)
    prev, mid, nxt = _neighbours(p, closed)
    chord = nxt - prev
    length = np.hypot(*chord.T)
    normal = np.divide(
        np.column_stack([-chord[:, 1], chord[:, 0]]),
        length[:, None],
        out=np.zeros_like(chord),
        where=length[:, None] > 0,
    )
    return mid, mid - scale * curvature(p, closed)[:, None] * normal


def fit_circle(points: ArrayLike) -> tuple[np.ndarray, float]:
    """Best circle through the points: the algebraic (Kåsa) fit, refined by Gauss–Newton on the
    geometric distances ``|p − c| − r``. Returns ``(centre, radius)``."""
    p = as_points(points)
    if len(p) < 3:
        raise InputError(f"fit_circle needs at least 3 points, got {len(p)}")
    origin = p.mean(axis=0)
    q = p - origin
    system = np.column_stack([q, np.ones(len(q))])
    (d, e, f), *_ = np.linalg.lstsq(system, -(q**2).sum(axis=1), rcond=None)
    centre = np.array([-d / 2, -e / 2])
    radius = np.sqrt(max(centre @ centre - f, 0.0))
    for _ in range(20):
        offset = q - centre
        distance = np.hypot(*offset.T)
        if not np.all(distance > 0):
            break
        jacobian = np.column_stack([-offset / distance[:, None], -np.ones(len(q))])
        step, *_ = np.linalg.lstsq(jacobian, -(distance - radius), rcond=None)
        centre, radius = centre + step[:2], radius + step[2]
        if np.abs(step).max() <= 1e-15 * max(radius, 1.0):
            break
    return centre + origin, float(abs(radius))


def radial_deviation(points: ArrayLike, center: ArrayLike, radius: float) -> float:
    """Largest ``| |p − c| − r | / r`` over the points."""
    p = as_points(points)
    return float(np.max(np.abs(np.hypot(*(p - np.asarray(center, dtype=float)).T) - radius)) / radius)


def tangency_error(points: ArrayLike, center: ArrayLike, radius: float, closed: bool = True) -> float:
    """Largest ``|distance(centre, edge line) − r| / r`` over the edges."""
    p = as_points(points)
    q = np.roll(p, -1, 0) if closed else p[1:]
    p = p if closed else p[:-1]
    e = q - p
    distance = np.abs(_cross(e, p - np.asarray(center, dtype=float))) / np.hypot(*e.T)
    return float(np.max(np.abs(distance - radius)) / radius)


def incircle(points: ArrayLike) -> tuple[np.ndarray, float] | None:
    """``(centre, radius)`` of the circle tangent to every edge of a closed polygon whose vertices all
    turn the same way (a convex or star polygon), or ``None`` when it has none."""
    p = as_points(points)
    sines = turn_sines(p)
    if len(p) < 3 or not (np.all(sines > 0) or np.all(sines < 0)):
        return None
    side = 1.0 if sines[0] > 0 else -1.0
    e = np.roll(p, -1, 0) - p
    # The centre is at signed distance r to the left (right) of every edge: one linear system.
    normal = side * np.column_stack([-e[:, 1], e[:, 0]]) / np.hypot(*e.T)[:, None]
    rhs = np.einsum("ij,ij->i", normal, p)
    system = np.column_stack([normal, -np.ones(len(p))])
    solution, *_ = np.linalg.lstsq(system, rhs, rcond=None)
    centre, r = solution[:2], float(solution[2])
    if not r > 0 or np.abs(system @ solution - rhs).max() > THRESHOLDS["INCIRCLE_RESIDUAL"] * r:
        return None
    return centre, r


def _differences(p: np.ndarray, order: int, closed: bool) -> np.ndarray:
    d = p
    for _ in range(order):
        d = np.roll(d, -1, 0) - d if closed else np.diff(d, axis=0)
    return d


@dataclass(frozen=True)
class Smoothness:
    """Figures of one scheme on one polygon, per level ``0 .. levels``.

    ``differences[k][L]`` is the largest k-th difference of the level-L points; ``rates[k][L]`` its
    decay from level L−1 as an exponent of the arity (``log_a(D_k(L−1)/D_k(L))``, NaN at level 0).
    For a limit curve of Hölder regularity s, ``rates[k] → min(k, s)``, so the rate of an order above
    s measures s: ``exponent`` is that of the highest order at ``exponent_level``, the last level whose
    differences stand clear of rounding (2 for Chaikin's quadratic B-spline, 5 for the quintic one).
    For a nonlinear scheme it is the regularity of the points as a sequence, which uneven spacing
    limits; the turning angles and curvature speak of the curve's shape. ``max_turning_angle[L]``
    halves per binary level on a C¹ limit; ``angle_decay`` is its last ratio.
    ``curvature_max``/``curvature_min`` are the largest and smallest discrete curvature;
    ``curvature_bounded`` says whether the largest settles: its last change is at most 60% of the
    one before (geometric convergence) or negligible.
    """

    scheme: str
    arity: int
    levels: np.ndarray
    differences: dict[int, np.ndarray]
    rates: dict[int, np.ndarray]
    exponent: float
    exponent_level: int
    max_turning_angle: np.ndarray
    angle_decay: float
    curvature_max: np.ndarray
    curvature_min: np.ndarray
    curvature_bounded: bool
    params: dict[str, float] = field(default_factory=dict)


def smoothness(
    scheme: Any,
    polygon: ArrayLike,
    levels: int = 7,
    closed: bool = True,
    orders: tuple[int, ...] = (1, 2, 3, 4, 5, 6),
    **params: float,
) -> Smoothness:
    """Subdivide level by level and measure how the curve settles (see ``Smoothness``). Open curves
    are measured away from their ends (the middle 80%), where the end rules do not reach."""
    chosen = make_scheme(scheme, **params) if isinstance(scheme, str) else scheme.with_params(**params)
    if levels < 2:
        raise InputError(f"smoothness needs at least 2 levels, got {levels}")
    curves = [as_points(polygon)]
    for _ in range(levels):
        curves.append(chosen.step(curves[-1], closed))

    def inner(p: np.ndarray) -> np.ndarray:
        if closed:
            return p
        cut = len(p) // 10
        return p[cut : len(p) - cut]

    diffs = {k: np.array([np.hypot(*_differences(inner(p), k, closed).T).max() for p in curves]) for k in orders}
    a = chosen.arity
    with np.errstate(divide="ignore", invalid="ignore"):
        rates = {k: np.concatenate([[np.nan], np.log(d[:-1] / d[1:]) / np.log(a)]) for k, d in diffs.items()}
    angles = np.array([turning_angles(inner(p), closed).max() for p in curves])
    kappa = [curvature(inner(p), closed) for p in curves]
    kmax = np.array([np.abs(k).max() for k in kappa])
    kmin = np.array([np.abs(k).min() for k in kappa])
    # Bounded: the largest curvature settles geometrically (its last change at most 60% of the one
    # before, or negligible); a steady or growing increment is a slow blow-up, as in lian4's spikes.
    step, before = abs(kmax[-1] - kmax[-2]), abs(kmax[-2] - kmax[-3])
    bounded = bool(step <= 0.6 * before or step <= 1e-4 * kmax[-1])
    top = max(orders)
    # Rounding puts a floor under the differences, ~2^k ε times the curve's size: measure above it.
    extent = float(np.ptp(curves[0], axis=0).max()) or 1.0
    floor = 100 * 2.0**top * np.finfo(float).eps * extent
    usable = [L for L in range(1, levels + 1) if diffs[top][L] >= floor]
    at = usable[-1] if usable else levels
    return Smoothness(
        chosen.name,
        a,
        np.arange(levels + 1),
        diffs,
        rates,
        float(rates[top][at]),
        at,
        angles,
        float(angles[-1] / angles[-2]) if angles[-2] > 0 else float("nan"),
        kmax,
        kmin,
        bounded,
        dict(chosen.params),
    )


def compare(schemes: Any, polygon: ArrayLike, levels: int = 6, closed: bool = True) -> dict[str, list[Any]]:
    """A table (dict of equal-length columns) of the figures above, one row per scheme: the circle
    error (tangency to the polygon's incircle for an incircle scheme, else the radial deviation from
    the best-fitting circle), the smoothness exponent, the last turning-angle decay and the
    curvature's range and whether it stays bounded."""
    columns: dict[str, list[Any]] = {
        k: []
        for k in (
            "scheme",
            "points",
            "circle",
            "circle_error",
            "exponent",
            "angle_decay",
            "curvature_min",
            "curvature_max",
            "curvature_bounded",
        )
    }
    circle = incircle(polygon) if closed else None
    for item in schemes:
        chosen = make_scheme(item) if isinstance(item, str) else item
        figures = smoothness(chosen, polygon, levels, closed)
        curve = chosen.subdivide(polygon, levels, closed)
        if circle is not None and chosen.preserves == "incircle":
            kind, error = "incircle tangency", tangency_error(curve, *circle, closed=closed)
        else:
            kind, error = "best-fit radial", radial_deviation(curve, *fit_circle(curve))
        for key, value in (
            ("scheme", chosen.name),
            ("points", len(curve)),
            ("circle", kind),
            ("circle_error", error),
            ("exponent", figures.exponent),
            ("angle_decay", figures.angle_decay),
            ("curvature_min", float(figures.curvature_min[-1])),
            ("curvature_max", float(figures.curvature_max[-1])),
            ("curvature_bounded", figures.curvature_bounded),
        ):
            columns[key].append(value)
    return columns
