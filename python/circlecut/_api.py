"""The functional API: ``subdivide``, ``scheme``, ``schemes``."""

from __future__ import annotations

import numpy as np

from . import _native
from ._checks import as_count, as_points
from ._levels import by_accuracy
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


def _resolve(chosen, params: dict) -> Scheme | NonlinearScheme:
    """A scheme object from a name or an object, with ``params`` applied."""
    if isinstance(chosen, str):
        return scheme(chosen, **params)
    if isinstance(chosen, (Scheme, NonlinearScheme)):
        return chosen.with_params(**params) if params else chosen
    raise InputError(f"scheme must be a name or a scheme object, got {chosen!r}")


def subdivide(points, scheme: str | Scheme | NonlinearScheme = "lian4", levels: int | None = None,
              closed: bool = True, *, keep_ends: bool = True, max_points: int = DEFAULT_MAX_POINTS,
              threads: int | None = None, tolerance: float | None = None, max_segment: float | None = None,
              **params) -> np.ndarray:
    """Subdivide a polygon ``levels`` times; returns an ``(N, 2)`` float64 array.

    ``points`` is any ``(n, 2)`` array-like of real numbers; ``scheme`` a name or a scheme object,
    ``params`` its parameters (``kappa``, ``eps`` for lian4, ``w`` for dlg4/lian3/lian3b). Open
    polygons (``closed=False``) keep their end points unless ``keep_ends=False``. Bad input raises
    ``circlecut.InputError`` naming the problem; so does an output over ``max_points`` points.
    ``threads`` caps the threads of large levels (default: every core; the result is the same).

    Instead of ``levels`` (default 1), ``tolerance=T`` takes the fewest levels whose curve is within T
    of the next level's (an upper bound of their Hausdorff distance, from the canonical order), and
    ``max_segment=S`` levels until no edge is longer than S; both together satisfy both.

    >>> import circlecut
    >>> circlecut.subdivide([[1, 1], [-1, 1], [-1, -1], [1, -1]], "lian4", levels=3).shape
    (32, 2)
    """
    chosen = _resolve(scheme, params)
    if tolerance is not None or max_segment is not None:
        if levels is not None:
            raise InputError("give levels, or tolerance/max_segment to choose them, not both")
        return by_accuracy(chosen, as_points(points), bool(closed), bool(keep_ends), as_count("max_points", max_points),
                           tolerance, max_segment)
    return chosen.subdivide(points, 1 if levels is None else levels, closed=closed, keep_ends=keep_ends,
                            max_points=max_points, threads=threads)


def subdivide_many(coords, offsets=None, scheme: str | Scheme | NonlinearScheme = "lian4", levels: int = 1,
                   closed=True, *, keep_ends: bool = True, max_points: int = DEFAULT_MAX_POINTS,
                   threads: int | None = None, **params) -> tuple[np.ndarray, np.ndarray]:
    """Subdivide many curves in one native call; returns ``(coords, offsets)`` of the results.

    The curves are ragged arrays: ``coords`` ``(N, 2)`` holds them one after another and curve ``i``
    is ``coords[offsets[i]:offsets[i + 1]]`` (``offsets`` has ``m + 1`` entries, from 0 to ``N``);
    or ``coords`` is a list of ``(n_i, 2)`` arrays and ``offsets`` is left out. ``closed`` is one bool
    or one per curve. A bad curve raises ``InputError`` naming its index.

    >>> import circlecut
    >>> out, offsets = circlecut.subdivide_many([[[0, 0], [2, 0], [1, 2]], [[0, 0], [1, 1]]], None, "chaikin", 2,
    ...                                         closed=[True, False])
    >>> offsets.tolist()
    [0, 12, 20]
    """
    if offsets is None:
        if not isinstance(coords, (list, tuple)):
            raise InputError("without offsets, coords must be a list of (n, 2) arrays")
        curves = [as_points(c, f"curve {i}") for i, c in enumerate(coords)]
        offsets = np.concatenate([[0], np.cumsum([len(c) for c in curves])]).astype(np.int64)
        coords = np.concatenate(curves) if curves else np.zeros((0, 2))
    else:
        coords = as_points(coords, "coords")
        offsets = np.asarray(offsets)
        if offsets.ndim != 1 or offsets.dtype.kind not in "iu":
            raise InputError(f"offsets must be a 1-d array of whole numbers, got shape {offsets.shape}, dtype {offsets.dtype}")
        offsets = np.ascontiguousarray(offsets, dtype=np.int64)
    flags = np.asarray(closed)
    if flags.dtype != np.bool_ or flags.ndim > 1:
        raise InputError(f"closed must be a bool or a 1-d array of bools, got {closed!r}"[:120])
    flags = np.ascontiguousarray(flags.reshape(-1))
    chosen = _resolve(scheme, params)
    levels = as_count("levels", levels)
    if isinstance(chosen, Scheme):
        return chosen._native.subdivide_many(coords, offsets, flags, bool(keep_ends), levels,
                                             as_count("max_points", max_points),
                                             None if threads is None else as_count("threads", threads))
    # A rule written in Python: one curve at a time.
    if len(flags) not in (1, len(offsets) - 1):
        raise InputError(f"offsets[0]: closed has {len(flags)} entries for {len(offsets) - 1} curves")
    results = []
    for i in range(len(offsets) - 1):
        try:
            results.append(chosen.subdivide(coords[offsets[i]:offsets[i + 1]], levels,
                                            closed=bool(flags[0 if len(flags) == 1 else i]), keep_ends=keep_ends))
        except InputError as exc:
            raise InputError(f"curve {i}: {exc}") from None
    lengths = [len(r) for r in results]
    return (np.concatenate(results) if results else np.zeros((0, 2)),
            np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64))
