"""The one smoothing path: curves in, curves out, whatever they came from (an array, a batch, a
document of any format, a GeoDataFrame).

The core plans and makes it all in one call (``circlecut::smooth_collection``): curves cut at their
kept corners into pieces, the point budget, each piece's level (``options.levels``, or the fewest
that reach ``tolerance`` and ``max_segment``), progress between batches, the ``on_invalid`` policy
(pieces that cross where their input did not are held back a level at a time, or named), and the
pieces joined again. Here the curves become one ragged array, the settings one request, and the
core's errors name the caller's curve (its label, or ``curve i``).

The levels are made by the scheme itself, or by a user's rule written in Python
(``NonlinearScheme._smooth``), which the core calls back. Each job's result depends only on the job,
so any split of the jobs gives the same results, bit for bit.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _native
from .corners import listed_corners
from .errors import InputError, Located, relabel, render
from .options import ON_INVALID, Options
from .ragged import Ragged

Points = NDArray[np.float64]
#: Told ``(curves done, curves)`` as the work goes; ``done`` may be fractional within one long curve.
Progress = Callable[[float, int], None]
#: What makes a batch's levels, as ``Scheme._smooth`` does: ``(coords, offsets, closed, request,
#: ceilings)`` in, ``(coords, offsets, levels, bounds, counted)`` out; an error names a curve by its
#: place in the batch (``curve``).
Smooth = Callable[..., tuple[Points, NDArray[np.int64], NDArray[np.int64], NDArray[np.float64], int]]


@dataclass
class Report:
    """What a call did beyond its levels: how many jobs (curves, borders or pieces) it smoothed and
    how many it held back below their level to keep the geometry valid, with their labels."""

    jobs: int = 0
    held_back: int = 0
    held_back_labels: list[str] = field(default_factory=list)


def smooth_arrays(
    chosen: Any,
    curves: Sequence[Points],
    closed: NDArray[np.bool_],
    options: Options,
    *,
    labels: Sequence[str | None] | None = None,
    single: bool = False,
    progress: Progress | None = None,
    groups: Sequence[int] | NDArray[np.int64] | None = None,
    corners: Sequence[Sequence[int] | None] | None = None,
    on_invalid: str = "keep",
    report: Report | None = None,
) -> tuple[Points, NDArray[np.int64]]:
    """Every curve smoothed by ``chosen`` with ``options``: the results as ragged arrays
    ``(coords, offsets)``. ``closed`` has one flag per curve; ``labels`` name the curves in errors
    (``None``: ``curve i``; ``single``: no name at all). ``groups`` says which curves may not cross one
    another (default: each curve only itself); ``corners`` gives each curve its own corner indices
    (default: ``options.corners`` for all); ``on_invalid`` is ``keep``, ``reduce`` or ``raise``."""
    if on_invalid not in ON_INVALID:
        raise InputError(f"on_invalid must be one of {', '.join(ON_INVALID)}, got {on_invalid!r}")

    def name(i: int) -> str | None:
        if single:
            return None
        label = labels[i] if labels is not None else None
        return label or f"curve {i}"

    lone = single and not options.by_accuracy and options.corners is None and options.keep_corners is None
    if lone and corners is None and report is None and chosen._rules_in_core:
        # One curve at fixed levels into an array numpy allocates (memory it reuses between calls):
        # nothing to plan, and the core tells progress after each level.
        points = np.ascontiguousarray(curves[0], dtype=np.float64)
        tell = None if progress is None else (lambda level, levels: progress(level / levels, 1))
        try:
            coords = chosen._run(points, options.level_count, bool(closed[0]), options.request(), tell)
        except (InputError, MemoryError) as exc:
            if not isinstance(exc, Located):
                raise
            raise _placed(exc, name) from None
        return coords, np.array([0, len(coords)], dtype=np.int64)
    ragged = Ragged.of(curves)
    flags = np.ascontiguousarray(np.broadcast_to(np.asarray(closed, dtype=bool), (len(ragged),)))
    per_curve = corners is not None
    values, cuts = listed_corners(corners if per_curve else options.corners, per_curve, ragged)
    collection = _native.Collection(
        ragged.coords,
        np.ascontiguousarray(ragged.offsets, dtype=np.int64),
        flags,
        None if groups is None else np.ascontiguousarray(groups, dtype=np.int64),
        values,
        cuts,
    )
    request = options.request().with_plan(options.keep_corners, on_invalid)
    try:
        coords, offsets, _, _, jobs, held = _native.smooth_collection(
            chosen._layout, collection, request, _runner(chosen), progress
        )
    except (InputError, MemoryError) as exc:
        if not isinstance(exc, Located):
            raise
        raise _placed(exc, name) from None
    if report is not None:
        report.jobs += jobs
        report.held_back += len(held)
        report.held_back_labels.extend(name(int(i)) or "the curve" for i in held.tolist())
    return coords, offsets


def _runner(chosen: Any) -> tuple[Smooth, int] | None:
    """What makes the levels, when not the core's scheme itself: the scheme's own ``_smooth`` (a
    rule written in Python, in the core's batches)."""
    if chosen._rules_in_core:
        return None
    return chosen._smooth, _native.CHUNK_POINTS


def _placed(error: Located, name: Callable[[int], str | None]) -> Located:
    """A core error about the caller's curve: named by its label, and a crossing by the other's."""
    curve = error.curve
    if curve is None:
        return error
    if error.kind == "crosses" and "other_curve" in error.values:
        other = name(int(error.values["other_curve"])) or "another curve"
        template = dict(_native.error_templates())["crosses"]
        detail = render(template, {**error.values, "other": other})
        error = type(error)(detail, index=error.index, curve=curve, values=error.values)
    label = name(curve)
    return relabel(error, label, None if label is None else curve)
