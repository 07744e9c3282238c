"""Scheme objects: immutable, named, with parameter values; built-in, linear user rules, or Python
nonlinear rules. ``scheme.with_params(...)`` returns a new scheme."""

from __future__ import annotations

from typing import Callable

import numpy as np

from . import _native
from ._checks import as_count, as_points, as_real
from ._native import InputError

TOLERANCES: dict = _native.tolerances()
DEFAULT_MAX_POINTS: int = TOLERANCES["DEFAULT_MAX_POINTS"]


class _Subdivision:
    """What every scheme object offers; subclasses define ``_run`` and the metadata."""

    __slots__ = ()

    def __setattr__(self, name, value):
        raise AttributeError(f"{type(self).__name__} is immutable: use with_params(...) for a changed copy")

    def subdivide(self, points, levels: int = 1, closed: bool = True, *, keep_ends: bool = True,
                  max_points: int = DEFAULT_MAX_POINTS, threads: int | None = None) -> np.ndarray:
        """``levels`` levels of this scheme; an ``(N, 2)`` float64 array (a copy for ``levels=0``).
        ``threads``: how many threads large levels may use (default: every core)."""
        if threads is not None:
            threads = as_count("threads", threads)
        return self._run(as_points(points), as_count("levels", levels), bool(closed), bool(keep_ends),
                         as_count("max_points", max_points), threads)

    def level_sizes(self, n: int, levels: int, *, closed: bool = True, keep_ends: bool = True,
                    max_points: int = DEFAULT_MAX_POINTS) -> list[int]:
        """Point counts of levels 0..levels for an ``n``-point polygon (InputError over the budget)."""
        return self._layout.level_sizes(as_count("n", n), as_count("levels", levels), bool(closed),
                                        bool(keep_ends), as_count("max_points", max_points))

    def step(self, points, closed: bool = True, *, keep_ends: bool = True) -> np.ndarray:
        """One level."""
        return self.subdivide(points, 1, closed=closed, keep_ends=keep_ends)

    def info(self) -> dict:
        """Name, arity, linear, interpolating, preserves and parameter values."""
        return {"name": self.name, "arity": self.arity, "linear": self.linear,
                "interpolating": self.interpolating, "preserves": self.preserves, "params": self.params}

    def __repr__(self):
        args = "".join(f", {k}={v!r}" for k, v in self.params.items())
        return f"{type(self).__name__}({self.name!r}{args})"


class Scheme(_Subdivision):
    """A scheme run by the native core: a built-in one (``circlecut.scheme(name)``) or a linear rule
    of the user's (``circlecut.LinearScheme``)."""

    __slots__ = ("_native",)

    def __init__(self, native: _native.Scheme):
        object.__setattr__(self, "_native", native)

    _layout = property(lambda self: self._native)
    name = property(lambda self: self._native.name)
    arity = property(lambda self: self._native.arity)
    vertex_slots = property(lambda self: self._native.vertex_slots, doc="points attached to each vertex")
    linear = property(lambda self: self._native.linear)
    interpolating = property(lambda self: self._native.interpolating)
    preserves = property(lambda self: self._native.preserves, doc="'incircle', 'circumcircle' or 'none'")
    params = property(lambda self: dict(self._native.params))
    rules = property(lambda self: self._native.rules, doc="masks [(offset, weight), ...] per slot, or None")

    def with_params(self, **params) -> Scheme:
        """A copy with these parameters changed; each is checked against its range."""
        native = self._native
        for key, value in params.items():
            native = native.with_param(key, as_real(self.name, key, value))
        return Scheme(native)

    def info(self) -> dict:
        """The registry entry of a built-in scheme (summary, equations, parameter ranges and docs) with
        this scheme's values; the same fields, as far as known, for a user's linear scheme."""
        if self._native.builtin:
            entry = next(d for d in _native.registry() if d["name"] == self.name)
            return {**entry, "values": self.params}
        return {**super().info(), "rules": self.rules}

    def _run(self, points, levels, closed, keep_ends, max_points, threads=None):
        return self._native.subdivide(points, levels, closed, keep_ends, max_points, threads)

    def __eq__(self, other):
        return isinstance(other, Scheme) and self._native == other._native

    def __hash__(self):
        return hash(self._native)


def LinearScheme(arity: int, rules, *, vertex_slots: int | None = None, name: str = "linear") -> Scheme:
    """A linear scheme from data, run by the native kernel.

    ``rules`` has one mask per output slot, a list of ``(offset, weight)`` with offsets relative to
    vertex ``P_k``. The first ``vertex_slots`` slots are attached to the vertex, the rest lie on edge
    ``E_k`` in order; ``None`` counts the leading slots centred on the vertex. Each mask's weights
    must sum to 1.

    >>> import circlecut
    >>> chaikin = circlecut.LinearScheme(2, [[(0, 0.75), (1, 0.25)], [(0, 0.25), (1, 0.75)]])
    >>> chaikin.subdivide([[0, 0], [4, 0], [4, 4]]).tolist()[:2]
    [[1.0, 0.0], [3.0, 0.0]]
    """
    try:
        masks = [[(int(offset), float(weight)) for offset, weight in mask] for mask in rules]
    except (TypeError, ValueError) as exc:
        raise InputError(f"invalid linear rule: rules must be lists of (offset, weight) pairs ({exc})") from None
    if vertex_slots is not None:
        vertex_slots = as_count("vertex_slots", vertex_slots)
    return Scheme(_native.Scheme.from_rules(str(name), as_count("arity", arity), masks, vertex_slots))


class NonlinearScheme(_Subdivision):
    """A nonlinear rule written in Python, vectorised over every neighbourhood of a level.

    ``rule(prev, p, q, following, **params)`` gets four ``(m, 2)`` arrays, row ``k`` being
    ``P_{k-1}, P_k, P_{k+1}, P_{k+2}`` around edge ``E_k``, and returns an ``(m, arity, 2)`` array:
    per row the ``vertex_slots`` points attached to ``P_k``, then the points on ``E_k``. Open
    polygons get mirror phantom ends as the built-in nonlinear schemes do; the last vertex's points
    come from a row whose ``q`` and ``following`` are phantoms.

    >>> import numpy as np, circlecut
    >>> midpoints = circlecut.NonlinearScheme("mid", 2, lambda a, p, q, b: np.stack([p, (p + q) / 2], 1),
    ...                                       vertex_slots=1)
    >>> midpoints.subdivide([[0, 0], [2, 0], [2, 2]]).tolist()[:2]
    [[0.0, 0.0], [1.0, 0.0]]
    """

    __slots__ = ("name", "arity", "vertex_slots", "interpolating", "preserves", "_rule", "_params", "_sizes")

    linear = False

    def __init__(self, name: str, arity: int, rule: Callable, *, vertex_slots: int = 0,
                 params: dict | None = None, interpolating: bool = False, preserves: str = "none"):
        arity, vertex_slots = as_count("arity", arity), as_count("vertex_slots", vertex_slots)
        if arity < 2 or vertex_slots >= arity:
            raise InputError(f"{name}: need arity >= 2 and vertex_slots < arity, got {arity} and {vertex_slots}")
        if not callable(rule):
            raise InputError(f"{name}: rule must be callable, got {rule!r}")
        fields = {
            "name": str(name), "arity": arity, "vertex_slots": vertex_slots,
            "interpolating": bool(interpolating), "preserves": str(preserves), "_rule": rule,
            "_params": {k: as_real(name, k, v) for k, v in (params or {}).items()},
            # Level sizes follow from arity and vertex slots alone: a native stand-in with the same
            # layout computes them, and the budget check, exactly as for the built-in schemes.
            "_sizes": _native.Scheme.from_rules(str(name), arity, [[(0, 1.0)]] * arity, vertex_slots),
        }
        for key, value in fields.items():
            object.__setattr__(self, key, value)

    params = property(lambda self: dict(self._params))
    _layout = property(lambda self: self._sizes)

    def with_params(self, **params) -> NonlinearScheme:
        unknown = sorted(set(params) - set(self._params))
        if unknown:
            known = ", ".join(self._params) or "no parameters"
            raise InputError(f"{self.name} has no parameter {unknown[0]!r} (it takes: {known})")
        return NonlinearScheme(self.name, self.arity, self._rule, vertex_slots=self.vertex_slots,
                               params={**self._params, **params}, interpolating=self.interpolating,
                               preserves=self.preserves)

    def _run(self, points, levels, closed, keep_ends, max_points, threads=None):
        self._sizes.level_sizes(len(points), levels, closed, keep_ends, max_points)
        for level in range(levels):
            points = self._level(points, closed, keep_ends, level)
        return points.copy() if levels == 0 else points

    def _level(self, points, closed, keep_ends, level):
        n, v = len(points), self.vertex_slots
        ext = _native.padded(points, closed, 1, 2, True)  # ext[i + 1] = P_i, i = -1 .. n + 1
        rows = n if closed else n - 1
        new = self._apply(ext, rows, level)
        if closed:
            return new
        last = self._apply(ext[n - 1:], 1, level).reshape(1, self.arity, 2)[:, :v].reshape(-1, 2)
        out = np.concatenate([new, last])
        if keep_ends and v == 0:
            out = np.concatenate([points[:1], out, points[-1:]])
        elif keep_ends:
            out[0], out[-1] = points[0], points[-1]
        return out

    def _apply(self, ext, rows, level):
        windows = [np.ascontiguousarray(ext[j:j + rows]) for j in range(4)]
        new = np.asarray(self._rule(*windows, **self._params), dtype=np.float64)
        if new.shape != (rows, self.arity, 2):
            raise InputError(f"{self.name}: the rule returned shape {new.shape}, expected ({rows}, {self.arity}, 2)")
        bad = np.flatnonzero(~np.isfinite(new).all(axis=2).ravel())
        if bad.size:
            raise InputError(f"{self.name}: the rule returned a non-finite point at level {level}, "
                             f"output index {bad[0]}")
        return new.reshape(-1, 2)
