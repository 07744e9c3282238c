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
from .corners import corners_of, is_one_point, join, pieces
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


class Jobs(Sequence[Job]):
    """Every job of a call as arrays, as the core takes them: the points (one ``Ragged``), and per
    job its closure, ends, the caller's curve and its group. Indexing gives a ``Job``."""

    __slots__ = ("closed", "group", "keep_ends", "owner", "points")

    def __init__(
        self,
        points: Ragged,
        closed: NDArray[np.bool_],
        keep_ends: NDArray[np.bool_],
        owner: NDArray[np.int64],
        group: NDArray[np.int64],
    ):
        self.points, self.closed, self.keep_ends, self.owner, self.group = points, closed, keep_ends, owner, group

    @classmethod
    def of(cls, jobs: Sequence[Job]) -> Jobs:
        if isinstance(jobs, Jobs):
            return jobs
        return cls(
            Ragged.of([job.points for job in jobs]),
            np.array([job.closed for job in jobs], dtype=bool),
            np.array([job.keep_ends for job in jobs], dtype=bool),
            np.array([job.owner for job in jobs], dtype=np.int64),
            np.array([job.group for job in jobs], dtype=np.int64),
        )

    def __len__(self) -> int:
        return len(self.closed)

    def __getitem__(self, j: int) -> Job:  # type: ignore[override]
        return Job(
            self.points[j], bool(self.closed[j]), bool(self.keep_ends[j]), int(self.owner[j]), int(self.group[j])
        )


class Results(Sequence[Points]):
    """Every job's points: the ragged arrays the core gave for runs of consecutive jobs, and the
    jobs made again since (the validity guard's). Indexing gives a job's points (a view)."""

    def __init__(self, count: int):
        self._count = count
        self._runs: list[tuple[int, Ragged]] = []  # (first job, its run's points)
        self._run_of = np.full(count, -1, dtype=np.int64)
        self._made_again: dict[int, Points] = {}

    @classmethod
    def of(cls, arrays: Sequence[Points]) -> Results:
        out = cls(len(arrays))
        if len(arrays):
            out.set_run(0, Ragged.of(arrays))
        return out

    def set_run(self, first: int, points: Ragged) -> None:
        """Jobs ``first``, ``first + 1``, … get the curves of ``points``."""
        self._run_of[first : first + len(points)] = len(self._runs)
        self._runs.append((first, points))
        if self._made_again:  # none on the common path: no loop over every job there
            for j in [j for j in self._made_again if first <= j < first + len(points)]:
                del self._made_again[j]

    def __len__(self) -> int:
        return self._count

    def __getitem__(self, j: int) -> Points:  # type: ignore[override]
        again = self._made_again.get(j)
        if again is not None:
            return again
        run = int(self._run_of[j])
        if run < 0:
            return np.zeros((0, 2))
        first, points = self._runs[run]
        return points[j - first]

    def __setitem__(self, j: int, points: Points) -> None:
        self._made_again[j] = points

    def ragged(self) -> Ragged:
        """Every job's points as one array: the runs end to end when they cover the jobs in order
        (one copy, no call per job), one job at a time otherwise."""
        order = [first for first, _ in self._runs]
        covered = sum(len(points) for _, points in self._runs)
        in_order = order == sorted(order) and len(set(order)) == len(order)
        if self._made_again or not self._runs or covered != self._count or not in_order:
            return Ragged.of([self[j] for j in range(self._count)])
        if len(self._runs) == 1:
            return self._runs[0][1]
        coords = np.concatenate([points.coords for _, points in self._runs])
        offsets = np.zeros(self._count + 1, dtype=np.int64)
        at = 0
        for first, points in self._runs:
            offsets[first + 1 : first + len(points) + 1] = points.offsets[1:] + at
            at += len(points.coords)
        return Ragged(coords, offsets)


@dataclass
class Computed:
    """Every job's result, level and bound on its distance to the limit curve (0 without a tolerance)."""

    results: Results
    levels: NDArray[np.int64]
    bounds: NDArray[np.float64]
    #: The points the budget counts: each level's size before thinning.
    counted: int = 0

    def __post_init__(self) -> None:
        if not isinstance(self.results, Results):
            self.results = Results.of(self.results)
        self.levels = np.asarray(self.levels, dtype=np.int64)
        self.bounds = np.asarray(self.bounds, dtype=np.float64)

    @classmethod
    def empty(cls, jobs: int) -> Computed:
        return cls(Results(jobs), np.zeros(jobs, dtype=np.int64), np.zeros(jobs))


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
        return relabel(error, None, position) if isinstance(error, Located) else error

    # Arrays that crossed a process boundary may come unaligned within the message that carried them.
    numbered = Jobs.of(jobs)
    numbered.owner = np.arange(len(numbered), dtype=np.int64)
    return _compute(chosen, numbered, np.arange(len(numbered)), np.asarray(ceilings), options, at, None)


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

    def about_curve(error: Exception, i: int) -> Exception:
        label = name(i)
        return relabel(error, label, i) if label is not None and isinstance(error, Located) else error

    group_of = np.arange(len(curves), dtype=np.int64) if groups is None else np.asarray(groups, dtype=np.int64)
    jobs, plans = _plan(curves, closed, options, about_curve, group_of, corners)
    if not options.by_accuracy:
        _check_budget(chosen, jobs, options.level_count, options.max_points)
    ceilings = np.full(len(jobs), MAX_LEVELS, dtype=np.int64)
    engine = _ENGINE.get()
    if engine is None or not len(jobs):
        computed = _compute(chosen, jobs, np.arange(len(jobs)), ceilings, options, about_curve, progress)
    else:
        try:
            computed = engine(chosen, list(jobs), ceilings.tolist(), options)
        except (InputError, MemoryError) as exc:
            position = getattr(exc, "curve", None)
            raise about_curve(exc, int(jobs.owner[position if position is not None else 0])) from None
    _within_budget(computed.counted, int(computed.levels.max(initial=0)), options.max_points)
    results = computed.results
    held: set[int] = set()
    if on_invalid != "keep" and len(jobs):
        held = _keep_valid(chosen, jobs, computed, options, about_curve, on_invalid, name)
    if report is not None:
        report.jobs += len(jobs)
        report.held_back += len(held)
        report.held_back_labels.extend(name(int(jobs.owner[j])) or "the curve" for j in sorted(held))
    if plans is None:  # a job per curve, in order
        whole = results.ragged()
        return whole.coords, whole.offsets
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
    about_curve: Callable[[Exception, int], Exception],
    groups: NDArray[np.int64],
    corners: Sequence[Sequence[int] | None] | None,
) -> tuple[Jobs, list[Any] | None]:
    """The jobs, and per curve its job or its pieces (a job index, or a still piece passed through);
    no plans when every curve is its own job (no corners asked for)."""
    flags = np.asarray(closed, dtype=bool)
    listed_corners = [options.corners] if corners is None else corners
    if options.keep_corners is None and all(c is None for c in listed_corners):
        count = len(curves)
        jobs = Jobs(
            Ragged.of(curves),
            flags.copy(),
            np.full(count, options.keep_ends, dtype=bool),
            np.arange(count, dtype=np.int64),
            groups,
        )
        return jobs, None
    wanted = [
        options.keep_corners is not None or (options.corners if corners is None else corners[i]) is not None
        for i in range(len(curves))
    ]
    if not options.keep_ends:
        for i in np.flatnonzero(np.array(wanted, dtype=bool) & ~flags).tolist():
            error = InputError(
                "corners cut a curve into pieces that keep their ends: "
                "keep_ends=False does not go with keep_corners or corners"
            )
            raise about_curve(error, i)
    # Every curve's corners in one call to the core; a curve with a non-finite point gets none (the
    # core refuses it when it is smoothed, naming the point).
    ragged = Ragged.of(curves)
    try:
        found, cuts = corners_of(
            ragged, flags, options.keep_corners, options.corners if corners is None else corners, corners is not None
        )
    except InputError as exc:
        raise about_curve(relabel(exc, exc.label, None), exc.curve or 0) from None
    listed_jobs: list[Job] = []
    plans: list[Any] = []
    for i, points in enumerate(ragged):
        is_closed = bool(flags[i])
        own = found[cuts[i] : cuts[i + 1]]
        cut = pieces(points, is_closed, own) if wanted[i] and len(own) and len(points) >= 2 else None
        if cut is None:
            plans.append(len(listed_jobs))
            listed_jobs.append(Job(points, is_closed, options.keep_ends, i, int(groups[i])))
            continue
        plan: list[Any] = []
        for piece in cut:
            if is_one_point(piece):
                plan.append(piece)
            else:
                plan.append(len(listed_jobs))
                listed_jobs.append(Job(piece, False, True, i, int(groups[i])))
        plans.append(plan)
    return Jobs.of(listed_jobs), plans


def _check_budget(chosen: Any, jobs: Jobs, level: int, max_points: int) -> None:
    """The whole call's output at ``level`` levels within the budget, before any work. A curve the core
    refuses for its own reason (too few points, say) counts as empty here: its batch call names it."""
    if not len(jobs):
        return
    kinds = jobs.points.lengths * 4 + jobs.closed * 2 + jobs.keep_ends  # (length, closed, ends) as one key
    unique, counts = np.unique(kinds, return_counts=True)
    total = 0
    for kind, count in zip(unique.tolist(), counts.tolist()):
        length, is_closed, keep_ends = kind >> 2, kind & 2, kind & 1
        try:
            size = chosen.level_sizes(
                length, level, closed=bool(is_closed), keep_ends=bool(keep_ends), max_points=NATIVE_MAX
            )[-1]
        except TooManyPointsError:
            size = NATIVE_MAX + 1
        except InputError:
            size = 0
        total += size * count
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
    jobs: Jobs,
    which: NDArray[np.int64],
    ceilings: NDArray[np.int64],
    options: Options,
    about_curve: Callable[[Exception, int], Exception],
    progress: Progress | None,
    computed: Computed | None = None,
) -> Computed:
    """The jobs ``which``, each at most at its ceiling: a native request per kind of end and chunk of
    about ``CHUNK_POINTS`` input points, in which the core chooses, makes and thins every job's level;
    with fixed levels a lone curve in a call of its own (it may stream its levels, share them among
    threads and tell progress after each)."""
    computed = computed if computed is not None else Computed.empty(len(jobs))
    which = np.asarray(which, dtype=np.int64)
    lengths = jobs.points.lengths
    done = 0
    for ends in (False, True):
        members = which[jobs.keep_ends[which] == ends]
        if not len(members):
            continue
        request = options.request(keep_ends=ends)
        # Chunks of consecutive members, each closed once it holds CHUNK_POINTS input points.
        sizes = np.cumsum(lengths[members])
        start = 0
        while start < len(members):
            before = int(sizes[start - 1]) if start else 0
            stop = min(int(np.searchsorted(sizes, before + CHUNK_POINTS, side="left")) + 1, len(members))
            chunk = members[start:stop]
            first, last = int(chunk[0]), int(chunk[-1])
            consecutive = last - first == len(chunk) - 1
            try:
                if len(chunk) == 1 and not options.by_accuracy:
                    j = first
                    level = min(options.level_count, int(ceilings[j]))
                    tell = None if progress is None else _within(progress, done, len(which))
                    points = np.ascontiguousarray(jobs.points[j], dtype=np.float64)  # an arc may be a view
                    result = chosen._run(points, level, bool(jobs.closed[j]), request, tell)
                    computed.results[j] = result
                    computed.counted += len(result)
                    computed.levels[j], computed.bounds[j] = level, 0.0
                else:
                    # Consecutive jobs are a view of the batch; others (a guard's round) are gathered.
                    part = jobs.points[first : last + 1] if consecutive else Ragged.of([jobs.points[j] for j in chunk])
                    caps = ceilings[chunk]
                    out, out_offsets, levels, bounds, counted = chosen._smooth(
                        part.coords, part.offsets, jobs.closed[chunk], request, caps
                    )
                    computed.counted += counted
                    made = Ragged(out, out_offsets)
                    if consecutive:
                        computed.results.set_run(first, made)
                    else:
                        for k, j in enumerate(chunk.tolist()):
                            computed.results[j] = made[k]
                    computed.levels[chunk], computed.bounds[chunk] = levels, bounds
            except (InputError, MemoryError) as exc:
                inner = getattr(exc, "curve", None)
                at = int(chunk[inner]) if inner is not None and inner < len(chunk) else first
                raise about_curve(exc, int(jobs.owner[at])) from None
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
    curves: Sequence[Points],
    closed: Sequence[bool] | NDArray[np.bool_],
    groups: Sequence[int] | NDArray[np.int64],
    changed: Sequence[int] | None = None,
) -> set[tuple[int, int]]:
    """The pairs of curves (indices, ``i <= j``) of one group that cross or touch where they may not
    (``circlecut::crossings``); with ``changed`` (curve indices), only the pairs with one of them."""
    if not len(curves):
        return set()
    coords, offsets = _ragged(curves)
    flags = None
    if changed is not None:
        flags = np.zeros(len(curves), dtype=bool)
        flags[list(changed)] = True
    pairs = _native.crossings(
        coords, offsets, np.asarray(closed, dtype=bool), np.asarray(groups, dtype=np.int64), flags
    )
    return set(map(tuple, pairs.tolist())) if len(pairs) else set()


def _keep_valid(
    chosen: Any,
    jobs: Jobs,
    computed: Computed,
    options: Options,
    about_curve: Callable[[Exception, int], Exception],
    on_invalid: str,
    name: Callable[[int], str | None],
) -> set[int]:
    """Jobs that cross where their input did not are refined a level less until none does, down to
    their input; returns the jobs held back. With ``raise``, the first such crossing is an error."""
    flags, groups = jobs.closed, jobs.group
    levels, results = computed.levels, computed.results
    ceilings = np.full(len(jobs), MAX_LEVELS, dtype=np.int64)
    held: set[int] = set()
    # The contacts the input already had are allowed. They are looked up only for the curves found
    # in a contact, which on valid data smoothed well are none: one check of the output, not two.
    allowed: set[tuple[int, int]] = set()
    looked_up: set[int] = set()

    def new_contacts(pairs: set[tuple[int, int]]) -> set[tuple[int, int]]:
        unknown = {k for pair in pairs for k in pair} - looked_up
        if unknown:
            allowed.update(crossing_pairs(jobs.points, flags, groups, changed=sorted(unknown)))
            looked_up.update(unknown)
        return pairs - allowed

    pairs = new_contacts(crossing_pairs(results.ragged(), flags, groups))
    while True:
        offending = sorted({j for pair in pairs for j in pair if levels[j] > 0})
        if not offending:
            return held
        if on_invalid == "raise":
            i, j = min(pairs)
            what = "crosses itself" if i == j else f"crosses {name(int(jobs.owner[j])) or 'another curve'}"
            raise InputError(
                f"smoothed, it {what} (on_invalid='reduce' refines it less)",
                curve=int(jobs.owner[i]),
                label=name(int(jobs.owner[i])) or "the curve",
            )
        for j in offending:
            ceilings[j] = levels[j] - 1
            held.add(j)
        _compute(chosen, jobs, np.array(offending, dtype=np.int64), ceilings, options, about_curve, None, computed)
        for j in offending:
            if levels[j] == 0:
                results[j] = np.ascontiguousarray(jobs.points[j], dtype=np.float64)
        # Only the pairs of the curves just made again can have changed.
        again = set(offending)
        kept = {pair for pair in pairs if pair[0] not in again and pair[1] not in again}
        pairs = kept | new_contacts(crossing_pairs(results.ragged(), flags, groups, changed=offending))


def _ragged(arrays: Sequence[Points]) -> tuple[Points, NDArray[np.int64]]:
    # One curve (the core's own new array) or a Ragged already: no copy, which for a large curve
    # costs as much as a level.
    ragged = Ragged.of(arrays)
    return ragged.coords, ragged.offsets
