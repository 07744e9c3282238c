"""The functional API: ``subdivide`` (one polygon), ``subdivide_many`` (ragged arrays of many) and
``smooth_curves`` (the ``Curve`` objects of a document), all through the one smoothing path
(``circlecut.pipeline``) with one ``Options`` object."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._checks import as_points
from .document import Curve
from .errors import BadOffsetsError, InputError
from .options import Options
from .pipeline import Progress, smooth_arrays
from .schemes import NonlinearScheme, Scheme, resolve_scheme

SchemeLike = str | Scheme | NonlinearScheme


def subdivide(
    points: ArrayLike,
    scheme: SchemeLike = "lian4",
    levels: int | None = None,
    closed: bool = True,
    *,
    options: Options | None = None,
    **settings: Any,
) -> NDArray[np.float64]:
    """Subdivide one polygon; returns an ``(N, 2)`` float64 array.

    ``points`` is any ``(n, 2)`` array-like of real numbers; ``scheme`` a name (see ``schemes()``) or
    a scheme object. ``levels`` (default 1) and every other setting are those of ``circlecut.Options``
    (``tolerance``, ``max_segment``, ``keep_ends``, ``keep_corners``, ``corners``, ``max_points``,
    ``threads``), given as keywords or as ``options=``; the remaining keywords are the scheme's
    parameters (``kappa``, ``eps`` for lian4, ``w`` for dlg4/lian3/lian3b). Bad input raises an
    ``InputError`` subclass naming the problem; so does an output over the point budget.

    >>> import circlecut
    >>> circlecut.subdivide([[1, 1], [-1, 1], [-1, -1], [1, -1]], "lian4", levels=3).shape
    (32, 2)
    >>> circlecut.subdivide([[0, 0], [2, 0], [2, 2]], "chaikin", 1, closed=False, corners=[1]).tolist()
    [[0.0, 0.0], [0.5, 0.0], [1.5, 0.0], [2.0, 0.0], [2.0, 0.5], [2.0, 1.5], [2.0, 2.0]]
    """
    chosen, opts = resolve_scheme(scheme, levels, options, settings)
    coords, _ = smooth_arrays(chosen, [as_points(points)], np.array([bool(closed)]), opts, single=True)
    return coords


def subdivide_many(
    coords: Any,
    offsets: ArrayLike | None = None,
    scheme: SchemeLike = "lian4",
    levels: int | None = None,
    closed: Any = True,
    *,
    options: Options | None = None,
    **settings: Any,
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Subdivide many curves; returns ``(coords, offsets)`` of the results.

    The curves are ragged arrays: ``coords`` ``(N, 2)`` holds them one after another and curve ``i``
    is ``coords[offsets[i]:offsets[i + 1]]`` (``offsets`` has ``m + 1`` entries, from 0 to ``N``);
    or ``coords`` is a list of ``(n_i, 2)`` arrays and ``offsets`` is left out. ``closed`` is one bool
    or one per curve. The settings are those of ``subdivide``, curve by curve; with fixed levels the
    curves go to the core in batch calls, and the point budget holds for the whole output. A bad
    curve raises an error naming its index (``error.curve``).

    >>> import circlecut
    >>> out, offsets = circlecut.subdivide_many([[[0, 0], [2, 0], [1, 2]], [[0, 0], [1, 1]]], None, "chaikin", 2,
    ...                                         closed=[True, False])
    >>> offsets.tolist()
    [0, 12, 20]
    """
    chosen, opts = resolve_scheme(scheme, levels, options, settings)
    curves = _curves(coords, offsets)
    flags = np.asarray(closed)
    if flags.dtype != np.bool_ or flags.ndim > 1:
        raise InputError(f"closed must be a bool or a 1-d array of bools, got {closed!r}"[:120])
    flags = flags.reshape(-1)
    if len(flags) not in (1, len(curves)):
        raise BadOffsetsError(
            f"offsets[0]: closed has {len(flags)} entries for {len(curves)} curves (give one, or one per curve)",
            index=0,
        )
    return smooth_arrays(chosen, curves, np.broadcast_to(flags, len(curves)), opts)


def _curves(coords: Any, offsets: ArrayLike | None) -> list[NDArray[np.float64]]:
    """The curves of a ragged array (or of a list of arrays), checked as the core checks them."""
    if offsets is None:
        if not isinstance(coords, (list, tuple)):
            raise InputError("without offsets, coords must be a list of (n, 2) arrays")
        return [as_points(c, f"curve {i}") for i, c in enumerate(coords)]
    points = as_points(coords, "coords")
    cuts = np.asarray(offsets)
    if cuts.ndim != 1 or cuts.dtype.kind not in "iu":
        raise BadOffsetsError(
            f"offsets must be a 1-d array of whole numbers, got shape {cuts.shape}, dtype {cuts.dtype}", index=0
        )
    negative = np.flatnonzero(cuts < 0)
    if negative.size:
        i = int(negative[0])
        raise BadOffsetsError(f"offsets[{i}]: {cuts[i]} is negative", index=i)
    if len(cuts) == 0 or cuts[0] != 0:
        raise BadOffsetsError("offsets[0]: the first offset must be 0", index=0)
    if cuts[-1] != len(points):
        raise BadOffsetsError(
            f"offsets[{len(cuts) - 1}]: the last offset must be {len(points)} (the number of points), got {cuts[-1]}",
            index=len(cuts) - 1,
        )
    falls = np.flatnonzero(np.diff(cuts) < 0)
    if falls.size:
        i = int(falls[0]) + 1
        raise BadOffsetsError(f"offsets[{i}]: offsets must not decrease, got {cuts[i]} after {cuts[i - 1]}", index=i)
    return [points[cuts[i] : cuts[i + 1]] for i in range(len(cuts) - 1)]


def smooth_curves(
    curves: Sequence[Curve],
    scheme: SchemeLike = "lian4",
    levels: int | None = None,
    *,
    options: Options | None = None,
    progress: Progress | None = None,
    **settings: Any,
) -> None:
    """Smooth a document's ``Curve`` objects in place (each gets its new points); errors name a
    curve by its ``where`` label; ``progress(done, total)`` is called as the work goes."""
    chosen, opts = resolve_scheme(scheme, levels, options, settings)
    arrays = []
    for i, curve in enumerate(curves):
        try:
            arrays.append(as_points(curve.points))
        except InputError as exc:
            raise InputError(f"{curve.where or f'curve {i}'}: {exc}", curve=i, label=curve.where) from None
    flags = np.array([bool(c.closed) for c in curves], dtype=bool)
    coords, offsets = smooth_arrays(chosen, arrays, flags, opts, labels=[c.where for c in curves], progress=progress)
    for k, curve in enumerate(curves):
        curve.points = coords[offsets[k] : offsets[k + 1]]
