"""An independent arc fitter to count pieces against: greedy, three points, no tangent condition.

ArcWelder's method (FormerLurker's ArcWelder, which turns G1 runs into G2/G3): from the current
point, the run is extended point by point while one primitive still holds every point of it within
the tolerance: the segment from its first to its last point, or else the circle through its first,
middle and last points. The run then ends at the last point that held, and the next run starts
there. Pieces join at points but their tangents may jump, so it needs fewer pieces than a
tangent-continuous spline can: the count is a floor to compare circlecut's against, not a peer.
Written from that description with numpy alone; it shares no code with circlecut.
"""

from __future__ import annotations

import numpy as np

#: A circle wider than this many times the run's chord counts as no circle (the segment decides).
WIDEST = 1e6


def _circle(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray | None:
    """The centre of the circle through three points, None for collinear ones."""
    (ax, ay), (bx, by), (cx, cy) = a, b, c
    d = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by))
    if d == 0:
        return None
    aa, bb, cc = ax * ax + ay * ay, bx * bx + by * by, cx * cx + cy * cy
    return np.array(
        [(aa * (by - cy) + bb * (cy - ay) + cc * (ay - by)) / d, (aa * (cx - bx) + bb * (ax - cx) + cc * (bx - ax)) / d]
    )


def _holds(run: np.ndarray, tolerance: float) -> bool:
    a, b = run[0], run[-1]
    chord = b - a
    length_squared = float(chord @ chord)
    if length_squared > 0:
        t = np.clip((run - a) @ chord / length_squared, 0, 1)
        if np.hypot(*(run - a - np.outer(t, chord)).T).max() <= tolerance:
            return True
    centre = _circle(a, run[len(run) // 2], b)
    if centre is None:
        return False
    radius = float(np.hypot(*(a - centre)))
    if radius > WIDEST * max(np.sqrt(length_squared), tolerance):
        return False
    return bool(np.abs(np.hypot(*(run - centre).T) - radius).max() <= tolerance)


def pieces(points, tolerance: float, closed: bool = True) -> int:
    """How many segments and arcs the greedy fitter makes of ``points`` within ``tolerance``."""
    p = np.asarray(points, dtype=float)
    if closed:
        p = np.vstack([p, p[:1]])
    count, i = 0, 0
    while i < len(p) - 1:
        j = i + 1
        while j + 1 < len(p) and _holds(p[i : j + 2], tolerance):
            j += 1
        count, i = count + 1, j
    return count
