"""Validation at the boundary: everything that enters circlecut from Python passes here once."""

from __future__ import annotations

import numbers

import numpy as np

from ._native import InputError


def as_points(points, what: str = "points") -> np.ndarray:
    """An ``(n, 2)`` C-contiguous float64 copy-or-view of an array-like of real numbers."""
    try:
        array = np.asarray(points)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{what} must be an (n, 2) array of real numbers ({exc})") from None
    if array.dtype.kind == "O":
        # numpy would turn None into NaN: name the first entry that is no real number instead.
        for index, value in enumerate(array.flat):
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                where = f"point {index // 2}" if array.ndim == 2 and array.shape[-1] == 2 else f"entry {index}"
                raise InputError(f"{what} must be an (n, 2) array of real numbers: {where} has {value!r}")
        array = array.astype(np.float64)
    if array.dtype.kind not in "iuf":
        raise InputError(f"{what} must be an (n, 2) array of real numbers, got dtype {array.dtype}")
    if array.ndim != 2 or array.shape[1] != 2:
        raise InputError(f"{what} must have shape (n, 2), got shape {array.shape}")
    return np.ascontiguousarray(array, dtype=np.float64)


def as_count(name: str, value) -> int:
    """A whole number >= 0 (``levels``, ``max_points``)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InputError(f"{name} must be a whole number >= 0, got {value!r}")
    if value < 0:
        raise InputError(f"{name} must be a whole number >= 0, got {value}")
    return int(value)


def as_real(scheme: str, name: str, value) -> float:
    """A real parameter value; its range is checked by the core."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(f"{scheme}: parameter {name} must be a real number, got {value!r}")
    return float(value)


def as_finite_points(points, what: str = "points") -> np.ndarray:
    """``as_points``, and every coordinate finite (the analysis functions measure, they do not guess)."""
    array = as_points(points, what)
    bad = np.flatnonzero(~np.isfinite(array).all(axis=1))
    if bad.size:
        x, y = array[bad[0]]
        raise InputError(f"{what}: point {bad[0]} has a non-finite coordinate ({x}, {y})")
    return array
