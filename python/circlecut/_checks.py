"""Validation at the boundary: everything that enters circlecut from Python passes here once."""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _native
from .errors import KINDS, InputError, NonFiniteError, render

#: The largest count the native core takes (a usize): larger budgets mean "no limit".
NATIVE_MAX = 2**64 - 1
MAX_LEVELS: int = _native.thresholds()["MAX_LEVELS"]
_TEMPLATES = dict(_native.error_templates())


def as_points(points: Any, what: str = "points") -> NDArray[np.float64]:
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
        try:
            array = array.astype(np.float64)
        except OverflowError:
            raise InputError(f"{what}: a coordinate is too large for a float64") from None
    if array.dtype.kind not in "iuf":
        raise InputError(f"{what} must be an (n, 2) array of real numbers, got dtype {array.dtype}")
    if array.ndim != 2 or array.shape[1] != 2:
        raise InputError(f"{what} must have shape (n, 2), got shape {array.shape}")
    return np.ascontiguousarray(array, dtype=np.float64)


def as_count(name: str, value: Any) -> int:
    """A whole number >= 0 (``levels``, ``max_points``, ``threads``); numpy integers too."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise InputError(f"{name} must be a whole number >= 0, got {value!r}")
    if value < 0:
        raise InputError(f"{name} must be a whole number >= 0, got {value}")
    return int(value)


def as_levels(value: Any) -> int:
    """A level count the core can run: refused past its largest here, where Python's integers
    still hold the number (the core's word size would not), in the core's words."""
    levels = as_count("levels", value)
    if levels > MAX_LEVELS:
        raise core_error("too_many_levels", levels=levels, max=MAX_LEVELS)
    return levels


def native_count(value: int) -> int:
    """A count as the core takes it: above its largest, the largest (which no output reaches)."""
    return min(value, NATIVE_MAX)


def as_positive(name: str, value: Any) -> float:
    """A finite real number > 0 (``tolerance``, ``max_segment``); numpy scalars too."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise InputError(f"{name} must be a finite number > 0, got {shown(value)}")
    number = float(value)
    if not (number > 0 and np.isfinite(number)):
        raise InputError(f"{name} must be a finite number > 0, got {shown(value)}")
    return number


def shown(value: Any) -> str:
    """``value`` as an error line shows it: its repr, or for an array its shape and type, and at
    most 60 characters."""
    if isinstance(value, np.ndarray) and value.ndim:
        return f"an array of shape {value.shape} ({value.dtype})"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def as_flag(name: str, value: Any) -> bool:
    """``True`` or ``False`` (numpy's too): ``"no"`` is not a way to say False."""
    if isinstance(value, (bool, np.bool_)) or (
        isinstance(value, np.ndarray) and value.shape == () and value.dtype == bool
    ):
        return bool(value)
    raise InputError(f"{name} must be True or False, got {shown(value)}")


def as_real(scheme: str, name: str, value: Any) -> float:
    """A real parameter value; its range is checked by the core."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise InputError(f"{scheme}: parameter {name} must be a real number, got {shown(value)}")
    try:
        return float(value)
    except OverflowError:
        raise InputError(f"{scheme}: parameter {name} = {value} is too large for a float64") from None


def as_finite_points(points: Any, what: str = "points") -> NDArray[np.float64]:
    """``as_points``, and every coordinate finite (the analysis functions measure, they do not guess)."""
    array = as_points(points, what)
    bad = np.flatnonzero(~np.isfinite(array).all(axis=1))
    if bad.size:
        x, y = array[bad[0]]
        raise NonFiniteError(f"{what}: point {bad[0]} has a non-finite coordinate ({x}, {y})", index=int(bad[0]))
    return array


def core_error(kind: str, **fields: object) -> InputError:
    """The core's error of this kind, for a check made in Python: its message is rendered from the
    core's own template, numbers as ``%g`` writes them (as the core does)."""
    values = {
        k: v if isinstance(v, str) else format(v, "g") if isinstance(v, float) else str(v) for k, v in fields.items()
    }
    cls = KINDS.get(kind, InputError)
    made = cls(render(_TEMPLATES[kind], values), values=values)
    return made if isinstance(made, InputError) else InputError(made.detail, values=values)
