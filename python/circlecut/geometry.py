"""Plane geometry of control polygons that the schemes are judged by."""

from __future__ import annotations

import numpy as np

from ._checks import as_points
from ._scheme import TOLERANCES


def turn_sines(points, closed: bool = True) -> np.ndarray:
    """Signed sine of the turn at each vertex (interior vertices only when open); 0 beside a
    zero-length edge."""
    p = as_points(points)
    prev, nxt = (np.roll(p, 1, 0), np.roll(p, -1, 0)) if closed else (p[:-2], p[2:])
    mid = p if closed else p[1:-1]
    u, v = mid - prev, nxt - mid
    lengths = np.hypot(*u.T) * np.hypot(*v.T)
    cross = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
    return np.divide(cross, lengths, out=np.zeros_like(cross), where=lengths > 0)


def incircle(points) -> tuple[np.ndarray, float] | None:
    """``(centre, radius)`` of the circle tangent to every edge of a closed polygon whose vertices all
    turn the same way (a convex or star polygon), or ``None`` when there is no such circle."""
    p = as_points(points)
    sines = turn_sines(p)
    if len(p) < 3 or not (np.all(sines > 0) or np.all(sines < 0)):
        return None
    side = 1.0 if sines[0] > 0 else -1.0
    e = np.roll(p, -1, 0) - p
    length = np.hypot(*e.T)
    # The centre is at signed distance r to the left (right) of every edge: one linear system.
    normal = side * np.column_stack([-e[:, 1], e[:, 0]]) / length[:, None]
    rhs = np.einsum("ij,ij->i", normal, p)
    system = np.column_stack([normal, -np.ones(len(p))])
    (cx, cy, r), *_ = np.linalg.lstsq(system, rhs, rcond=None)
    if not r > 0:
        return None
    residual = np.abs(system @ np.array([cx, cy, r]) - rhs).max()
    if residual > TOLERANCES["INCIRCLE_RESIDUAL"] * r:
        return None
    return np.array([cx, cy]), float(r)


def tangency_error(points, center, radius: float, closed: bool = True) -> float:
    """Largest ``|distance(centre, edge line) − r| / r`` over the edges."""
    p = as_points(points)
    q = np.roll(p, -1, 0) if closed else p[1:]
    p = p if closed else p[:-1]
    e = q - p
    d = p - np.asarray(center, dtype=float)
    distance = np.abs(e[:, 0] * d[:, 1] - e[:, 1] * d[:, 0]) / np.hypot(*e.T)
    return float(np.max(np.abs(distance - radius)) / radius)
