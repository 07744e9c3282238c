"""The one smoothing path: curves in, curves out, whatever they came from (an array, a batch, a
document of any format, a GeoDataFrame).

1. Curves with corners (``keep_corners``, ``corners``) are cut into open pieces that keep their ends:
   the *jobs*.
2. With fixed levels, the point budget is checked for the whole call before any work.
3. The jobs run as native requests (``circlecut::smooth_many``), a request per kind of end, of about
   ``CHUNK_POINTS`` input points each (progress is reported between them): the core decides each
   job's level (``options.levels``, or the fewest that reach ``tolerance`` and ``max_segment``),
   makes it once and, with a tolerance, drops every point the result can do without. Within
   ``computing_with(engine)`` the engine runs them instead (``integrations.dask`` sends them to a
   cluster); each job's result depends only on the job, so any split of the jobs gives the same
   results, bit for bit.
4. With levels by accuracy, the point budget is checked for the whole call on the levels chosen.
5. If asked (``on_invalid``), jobs that now cross themselves or one another where their input did
   not are refined less, level by level, down to their input if need be (``reduce``); or the call
   fails naming the curve (``raise``).
6. Pieces are joined again; errors name the caller's curve (its label, or ``curve i``).

The scheme is any circlecut scheme object (it brings its own ``_run``, ``_smooth`` and ``_layout``).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _native
from ._checks import NATIVE_MAX
from .accuracy import MAX_LEVELS
from .corners import corner_indices, is_still, join, pieces
from .errors import InputError, Located, TooManyPointsError, relabel
from .options import ON_INVALID, Options
from .ragged import Ragged

#: Input points per native batch call, so that progress can be shown between calls.
CHUNK_POINTS = 1 << 16

Points = NDArray[np.float64]
#: Told ``(curves done, curves)`` as the work goes; ``done`` may be fractional within one long curve.
Progress = Callable[[float, int], None]


@dataclass
class Report:
    """What a call did beyond its levels: how many jobs (curves, arcs or pieces) it smoothed and how
    many it held back below their level to keep the geometry valid, with their labels."""

    jobs: int = 0
    held_back: int = 0
    held_back_labels: list[str] = field(default_factory=list)


class Job:
    """A curve, or a piece of one, to smooth: its points, closure, ends, the caller's curve, and the
    group of curves it may not cross."""

    __slots__ = ("closed", "group", "keep_ends", "owner", "points")

    def __init__(self, points: Points, closed: bool, keep_ends: bool, owner: int, group: int):
        self.points, self.closed, self.keep_ends, self.owner, self.group = points, closed, keep_ends, owner, group

    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]:
        return Job, (self.points, self.closed, self.keep_ends, self.owner, self.group)


@dataclass
class Computed:
    """Every job's result, level and bound on its distance to the limit curve (0 without a tolerance)."""

    results: list[Points]
    levels: list[int]
    bounds: list[float]
    #: The points the budget counts: each level's size before thinning.
    counted: int = 0

    @classmethod
    def empty(cls, jobs: int) -> Computed:
        return cls([np.zeros((0, 2))] * jobs, [0] * jobs, [0.0] * jobs)


#: ``engine(chosen, jobs, ceilings, options)``: every job at most at its ceiling, in order, as
#: ``compute_jobs`` gives them; an error names the job by its position (``curve``).
Engine = Callable[[Any, list[Job], list[int], Options], Computed]
_ENGINE: ContextVar[Engine | None] = ContextVar("circlecut_engine", default=None)


@contextmanager
def computing_with(engine: Engine) -> Iterator[None]:
    """Within the block, the levels of every smoothing call are computed by ``engine``."""
    token = _ENGINE.set(engine)
    try:
        yield
    finally:
        _ENGINE.reset(token)


def compute_jobs(chosen: Any, jobs: list[Job], ceilings: list[int], options: Options) -> Computed:
    """The jobs (step 3), as an engine's worker runs a share of them; an error names the job by its
    position in ``jobs`` (``curve N: ...``)."""

    def at(error: Exception, position: int) -> Exception:
        return relabel(error, f"curve {position}", curve=position) if isinstance(error, Located) else error

    # Arrays that crossed a process boundary may come unaligned within the message that carried them.
    numbered = [
        Job(np.require(job.points, np.float64, ["C", "A"]), job.closed, job.keep_ends, k, job.group)
        for k, job in enumerate(jobs)
    ]
    return _compute(chosen, numbered, list(range(len(jobs))), ceilings, options, at, None)


def smooth_arrays(
    chosen: Any,
    curves: Sequence[Points],
    closed: NDArray[np.bool_],
    options: Options,
    *,
    labels: Sequence[str | None] | None = None,
    single: bool = False,
    progress: Progress | None = None,
    groups: Sequence[int] | None = None,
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

    def blame(error: Exception, i: int) -> Exception:
        label = name(i)
        return relabel(error, label, curve=i) if label is not None and isinstance(error, Located) else error

    group_of = list(range(len(curves))) if groups is None else list(groups)
    jobs, plans = _plan(curves, closed, options, blame, group_of, corners)
    if not options.by_accuracy:
        _check_budget(chosen, jobs, options.level_count, options.max_points)
    ceilings = [MAX_LEVELS] * len(jobs)
    engine = _ENGINE.get()
    if engine is None or not jobs:
        computed = _compute(chosen, jobs, list(range(len(jobs))), ceilings, options, blame, progress)
    else:
        try:
            computed = engine(chosen, jobs, ceilings, options)
        except (InputError, MemoryError) as exc:
            position = getattr(exc, "curve", None)
            raise blame(exc, jobs[position].owner if position is not None else jobs[0].owner) from None
        # Arrays that crossed a process boundary may come unaligned within the message that carried them.
        computed.results = [np.require(r, np.float64, ["C", "A"]) for r in computed.results]
    _within_budget(computed.counted, max(computed.levels, default=0), options.max_points)
    results = computed.results
    held: set[int] = set()
    if on_invalid != "keep" and jobs:
        held = _keep_valid(chosen, jobs, computed, options, blame, on_invalid, name)
    if report is not None:
        report.jobs += len(jobs)
        report.held_back += len(held)
        report.held_back_labels.extend(name(jobs[j].owner) or "the curve" for j in sorted(held))
    joined = []
    for i, plan in enumerate(plans):
        curve = (
            results[plan]
            if isinstance(plan, int)
            else join([results[p] if isinstance(p, int) else p for p in plan], bool(closed[i]))
        )
        joined.append(np.ascontiguousarray(curve, dtype=np.float64))
    return _ragged(joined)


def _plan(
    curves: Sequence[Points],
    closed: NDArray[np.bool_],
    options: Options,
    blame: Callable[[Exception, int], Exception],
    groups: list[int],
    corners: Sequence[Sequence[int] | None] | None,
) -> tuple[list[Job], list[Any]]:
    """The jobs, and per curve its job or its pieces (a job index, or a still piece passed through)."""
    jobs: list[Job] = []
    plans: list[Any] = []
    for i, points in enumerate(curves):
        is_closed = bool(closed[i])
        listed = options.corners if corners is None else corners[i]
        cut = None
        # A curve with a non-finite point has no corners to find: the core refuses it, naming the point.
        if (options.keep_corners is not None or listed is not None) and np.isfinite(points).all():
            try:
                if not is_closed and not options.keep_ends:
                    raise InputError(
                        "corners cut a curve into pieces that keep their ends: "
                        "keep_ends=False does not go with keep_corners or corners"
                    )
                found: Any = corner_indices(points, is_closed, options.keep_corners, listed) if len(points) else []
            except InputError as exc:
                raise blame(exc, i) from None
            if len(found) and len(points) >= 2:
                cut = pieces(points, is_closed, np.asarray(found))
        if cut is None:
            plans.append(len(jobs))
            jobs.append(Job(points, is_closed, options.keep_ends, i, groups[i]))
            continue
        plan: list[Any] = []
        for piece in cut:
            if is_still(piece):
                plan.append(piece)
            else:
                plan.append(len(jobs))
                jobs.append(Job(piece, False, True, i, groups[i]))
        plans.append(plan)
    return jobs, plans


def _check_budget(chosen: Any, jobs: list[Job], level: int, max_points: int) -> None:
    """The whole call's output at ``level`` levels within the budget, before any work. A curve the core
    refuses for its own reason (too few points, say) counts as empty here: its batch call names it."""
    sizes: dict[tuple[int, bool, bool], int] = {}
    total = 0
    for job in jobs:
        key = (len(job.points), job.closed, job.keep_ends)
        if key not in sizes:
            try:
                sizes[key] = chosen.level_sizes(key[0], level, closed=key[1], keep_ends=key[2], max_points=NATIVE_MAX)[
                    -1
                ]
            except TooManyPointsError:
                sizes[key] = NATIVE_MAX + 1
            except InputError:
                sizes[key] = 0
        total += sizes[key]
    _within_budget(total, level, max_points)


def _within_budget(total: int, most: int, max_points: int) -> None:
    """Refuses an output of ``total`` points (after at most ``most`` levels) over the budget."""
    if total > max_points:
        size = "more than 2**64" if total > NATIVE_MAX else str(total)
        raise TooManyPointsError(
            f"the output would have {size} points after {most} levels, over the budget of {max_points} points"
        )


def _compute(
    chosen: Any,
    jobs: list[Job],
    which: list[int],
    ceilings: list[int],
    options: Options,
    blame: Callable[[Exception, int], Exception],
    progress: Progress | None,
    computed: Computed | None = None,
) -> Computed:
    """The jobs ``which``, each at most at its ceiling: a native request per kind of end and chunk of
    about ``CHUNK_POINTS`` input points, in which the core chooses, makes and thins every job's level;
    with fixed levels a lone curve in a call of its own (it may stream its levels, share them among
    threads and tell progress after each)."""
    computed = computed if computed is not None else Computed.empty(len(jobs))
    done = 0
    by_ends: dict[bool, list[int]] = {}
    for j in which:
        by_ends.setdefault(jobs[j].keep_ends, []).append(j)
    for ends, members in sorted(by_ends.items()):
        request = options.request(keep_ends=ends)
        start = 0
        while start < len(members):
            stop, size = start, 0
            while stop < len(members) and (stop == start or size < CHUNK_POINTS):
                size += len(jobs[members[stop]].points)
                stop += 1
            chunk = members[start:stop]
            try:
                if len(chunk) == 1 and not options.by_accuracy:
                    j = chunk[0]
                    level = min(options.level_count, ceilings[j])
                    tell = None if progress is None else _within(progress, done, len(which))
                    points = np.ascontiguousarray(jobs[j].points, dtype=np.float64)  # an arc may be a view
                    computed.results[j] = chosen._run(points, level, jobs[j].closed, request, tell)
                    computed.counted += len(computed.results[j])
                    computed.levels[j], computed.bounds[j] = level, 0.0
                else:
                    coords, offsets = _ragged([jobs[j].points for j in chunk])
                    flags = np.array([jobs[j].closed for j in chunk], dtype=bool)
                    caps = np.array([ceilings[j] for j in chunk], dtype=np.int64)
                    out, out_offsets, levels, bounds, counted = chosen._smooth(coords, offsets, flags, request, caps)
                    computed.counted += counted
                    for k, j in enumerate(chunk):
                        computed.results[j] = out[out_offsets[k] : out_offsets[k + 1]]
                        computed.levels[j], computed.bounds[j] = int(levels[k]), float(bounds[k])
            except (InputError, MemoryError) as exc:
                inner = getattr(exc, "curve", None)
                at = chunk[inner] if inner is not None and inner < len(chunk) else chunk[0]
                raise blame(exc, jobs[at].owner) from None
            done += len(chunk)
            start = stop
            if progress is not None:
                progress(done, len(which))
    return computed


def _within(progress: Progress, done: int, total: int) -> Callable[[int, int], None]:
    """Progress through one curve's levels as a fraction of the curve after ``done`` curves."""

    def tell(level: int, levels: int) -> None:
        progress(done + level / levels, total)

    return tell


def crossing_pairs(
    curves: Sequence[Points], closed: Sequence[bool], groups: Sequence[int], changed: Sequence[int] | None = None
) -> set[tuple[int, int]]:
    """The pairs of curves (indices, ``i <= j``) of one group that cross or touch where they may not
    (``circlecut::crossings``); with ``changed`` (curve indices), only the pairs with one of them."""
    if not curves:
        return set()
    coords, offsets = _ragged(curves)
    flags = None
    if changed is not None:
        flags = np.zeros(len(curves), dtype=bool)
        flags[list(changed)] = True
    pairs = _native.crossings(
        coords, offsets, np.asarray(closed, dtype=bool), np.asarray(groups, dtype=np.int64), flags
    )
    return {(int(i), int(j)) for i, j in pairs}


def _keep_valid(
    chosen: Any,
    jobs: list[Job],
    computed: Computed,
    options: Options,
    blame: Callable[[Exception, int], Exception],
    on_invalid: str,
    name: Callable[[int], str | None],
) -> set[int]:
    """Jobs that cross where their input did not are refined a level less until none does, down to
    their input; returns the jobs held back. With ``raise``, the first such crossing is an error."""
    flags = [job.closed for job in jobs]
    groups = [job.group for job in jobs]
    levels, results = computed.levels, computed.results
    ceilings = [MAX_LEVELS] * len(jobs)
    held: set[int] = set()
    # The contacts the input already had are allowed. They are looked up only for the curves found
    # in a contact, which on valid data smoothed well are none: one check of the output, not two.
    allowed: set[tuple[int, int]] = set()
    looked_up: set[int] = set()

    def new_contacts(pairs: set[tuple[int, int]]) -> set[tuple[int, int]]:
        unknown = {k for pair in pairs for k in pair} - looked_up
        if unknown:
            allowed.update(crossing_pairs([job.points for job in jobs], flags, groups, changed=sorted(unknown)))
            looked_up.update(unknown)
        return pairs - allowed

    pairs = new_contacts(crossing_pairs(results, flags, groups))
    while True:
        offending = sorted({j for pair in pairs for j in pair if levels[j] > 0})
        if not offending:
            return held
        if on_invalid == "raise":
            i, j = min(pairs)
            what = "crosses itself" if i == j else f"crosses {name(jobs[j].owner) or 'another curve'}"
            raise InputError(
                f"{name(jobs[i].owner) or 'the curve'}: smoothed, it {what} (on_invalid='reduce' refines it less)",
                curve=jobs[i].owner,
            )
        for j in offending:
            ceilings[j] = levels[j] - 1
            held.add(j)
        _compute(chosen, jobs, offending, ceilings, options, blame, None, computed)
        for j in offending:
            if levels[j] == 0:
                results[j] = np.ascontiguousarray(jobs[j].points, dtype=np.float64)
        # Only the pairs of the curves just made again can have changed.
        again = set(offending)
        kept = {pair for pair in pairs if pair[0] not in again and pair[1] not in again}
        pairs = kept | new_contacts(crossing_pairs(results, flags, groups, changed=offending))


def _ragged(arrays: Sequence[Points]) -> tuple[Points, NDArray[np.int64]]:
    # One curve (the core's own new array) or a Ragged already: no copy, which for a large curve
    # costs as much as a level.
    ragged = Ragged.of(arrays)
    return ragged.coords, ragged.offsets
