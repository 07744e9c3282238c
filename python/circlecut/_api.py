"""The functional API: ``subdivide``, ``scheme``, ``schemes``."""

from __future__ import annotations

import numpy as np

from . import _native
from ._native import InputError
from ._scheme import DEFAULT_MAX_POINTS, NonlinearScheme, Scheme


def scheme(name: str, **params) -> Scheme:
    """The built-in scheme ``name`` (see ``schemes()``) with these parameters changed.

    >>> import circlecut
    >>> circlecut.scheme("lian4", kappa=0.9)
    Scheme('lian4', kappa=0.9, eps=1e-12)
    """
    if not isinstance(name, str):
        raise InputError(f"scheme name must be a string, got {name!r}")
    return Scheme(_native.Scheme.named(name)).with_params(**params)


def schemes() -> list[dict]:
    """The registry: per built-in scheme its name, summary, arity, linear, interpolating, the circle it
    preserves ('incircle', 'circumcircle' or 'none'), the seed equations and its parameters."""
    return _native.registry()


def subdivide(points, scheme: str | Scheme | NonlinearScheme = "lian4", levels: int = 1, closed: bool = True, *,
              keep_ends: bool = True, max_points: int = DEFAULT_MAX_POINTS, threads: int | None = None,
              **params) -> np.ndarray:
    """Subdivide a polygon ``levels`` times; returns an ``(N, 2)`` float64 array.

    ``points`` is any ``(n, 2)`` array-like of real numbers; ``scheme`` a name or a scheme object,
    ``params`` its parameters (``kappa``, ``eps`` for lian4, ``w`` for dlg4/lian3/lian3b). Open
    polygons (``closed=False``) keep their end points unless ``keep_ends=False``. Bad input raises
    ``circlecut.InputError`` naming the problem; so does an output over ``max_points`` points.
    ``threads`` caps the threads of large levels (default: every core; the result is the same).

    >>> import circlecut
    >>> circlecut.subdivide([[1, 1], [-1, 1], [-1, -1], [1, -1]], "lian4", levels=3).shape
    (32, 2)
    """
    if isinstance(scheme, str):
        chosen = globals()["scheme"](scheme, **params)
    elif isinstance(scheme, (Scheme, NonlinearScheme)):
        chosen = scheme.with_params(**params) if params else scheme
    else:
        raise InputError(f"scheme must be a name or a scheme object, got {scheme!r}")
    return chosen.subdivide(points, levels, closed=closed, keep_ends=keep_ends, max_points=max_points, threads=threads)
