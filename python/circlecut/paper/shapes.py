"""Example polygons: the paper's shapes where it gives them, stand-ins with the same character where
it does not (each says which). Closed unless the name says open."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def regular(n: int, radius: float = 1.0, phase: float = 0.0, step: int = 1) -> np.ndarray:
    """Regular polygon (``step=1``) or star polygon ``{n/step}`` with circumradius ``radius``."""
    k = np.arange(n) * step
    angles = phase + 2 * np.pi * k / n
    return radius * np.column_stack([np.cos(angles), np.sin(angles)])


def tangential(angles: ArrayLike, center: ArrayLike = (0.0, 0.0), radius: float = 1.0) -> np.ndarray:
    """The polygon whose edges touch the circle at the given tangent-point angles (increasing, each gap
    below π): vertex ``i`` is where the tangents at ``angles[i-1]`` and ``angles[i]`` meet."""
    a = np.asarray(angles, dtype=float)
    prev = np.roll(a, 1)
    mid, half = (a + prev) / 2, (a - prev) / 2
    half = np.where(half < 0, half + np.pi, half)
    mid = np.where(a - prev < 0, mid + np.pi, mid)
    r = radius / np.cos(half)
    vertices: np.ndarray = np.asarray(center, dtype=float) + np.column_stack([r * np.cos(mid), r * np.sin(mid)])
    return vertices


SQUARE = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
#: The scalene triangle of the paper's Figs. 5, 7, 13 (the paper gives no coordinates; this one has
#: three clearly different angles).
SCALENE_TRIANGLE = np.array([[0.0, 0.0], [4.0, 0.0], [1.0, 3.0]])
#: Fig. 10(a): an irregular pentagon with an incircle (the unit circle).
TANGENTIAL_PENTAGON = tangential([0.0, 1.1, 2.5, 3.6, 5.0])
#: Fig. 10(b): the regular star polygon {5/2}.
STAR = regular(5, 2.0, np.pi / 2, step=2)
#: Fig. 15(a) stand-in: a non-convex pentagon.
NONCONVEX_PENTAGON = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [2.0, 1.2], [0.0, 3.0]])
#: Fig. 15(c) stand-in: a cross.
CROSS = np.array(
    [[1, -1], [3, -1], [3, 1], [1, 1], [1, 3], [-1, 3], [-1, 1], [-3, 1], [-3, -1], [-1, -1], [-1, -3], [1, -3]],
    dtype=float,
)
#: Fig. 16(c): a T shape whose vertices (−4, 0), (−1, 0), (1, 0), (4, 0) are each repeated.
T_SHAPE = np.array(
    [[-4, 0], [-4, 0], [-1, 0], [-1, 0], [-1, -5], [1, -5], [1, 0], [1, 0], [4, 0], [4, 0], [4, 2], [-4, 2]],
    dtype=float,
)
#: Fig. 17 stand-in: an open polygonal spiral.
SPIRAL_OPEN = np.array([[np.cos(t) * t, np.sin(t) * t] for t in np.linspace(0.5, 4 * np.pi, 14)])
#: Fig. 14(a) stand-in: an irregular convex quadrilateral.
QUADRILATERAL = np.array([[0.0, 0.0], [4.0, 0.0], [5.0, 3.0], [1.0, 4.0]])

EQUILATERAL_TRIANGLE = regular(3, 1.0, np.pi / 2)
REGULAR_PENTAGON = regular(5, 1.0, np.pi / 2)
REGULAR_HEXAGON = regular(6, 1.0)
#: Fig. 14(b) stand-in: an irregular convex hexagon (no incircle).
IRREGULAR_HEXAGON = np.array([[0.0, 0.0], [3.0, -0.5], [5.0, 1.0], [5.5, 3.5], [3.0, 5.0], [0.5, 3.5]])
#: Fig. 10(c) stand-in: an irregular star polygon, every turn to the left, winding twice.
IRREGULAR_STAR = regular(5, 2.0, np.pi / 2, step=2) * np.array([1.0, 1.0]) + np.array(
    [[0.0, 0.3], [0.25, -0.1], [-0.2, 0.2], [0.4, 0.25], [-0.1, -0.35]]
)
#: Fig. 15(d) stand-in: a second, thinner cross.
CROSS_THIN = np.array(
    [
        [0.5, -0.5],
        [4, -0.5],
        [4, 0.5],
        [0.5, 0.5],
        [0.5, 2],
        [-0.5, 2],
        [-0.5, 0.5],
        [-4, 0.5],
        [-4, -0.5],
        [-0.5, -0.5],
        [-0.5, -2],
        [0.5, -2],
    ],
    dtype=float,
)
#: Fig. 16(a) stand-in: a non-convex polygon with four corners (a dart).
DART = np.array([[0.0, 0.0], [4.0, 1.5], [0.0, 5.0], [1.2, 2.2]])
#: Fig. 12: impulses, open polylines along the x axis with one or two points raised.
IMPULSE_ONE = np.array([[x, 1.0 if x == 0 else 0.0] for x in range(-4, 5)], dtype=float)
IMPULSE_TWO = np.array([[x, 1.0 if x in (0, 1) else 0.0] for x in range(-4, 6)], dtype=float)

#: Name → (points, closed) for demos, golden vectors and tests.
SHAPES: dict[str, tuple[np.ndarray, bool]] = {
    "square": (SQUARE, True),
    "scalene_triangle": (SCALENE_TRIANGLE, True),
    "tangential_pentagon": (TANGENTIAL_PENTAGON, True),
    "star_5_2": (STAR, True),
    "nonconvex_pentagon": (NONCONVEX_PENTAGON, True),
    "quadrilateral": (QUADRILATERAL, True),
    "cross": (CROSS, True),
    "t_shape": (T_SHAPE, True),
    "spiral_open": (SPIRAL_OPEN, False),
}
