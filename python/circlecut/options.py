"""``Options``: how a curve is smoothed, beside the scheme: levels (or the accuracy that chooses
them), ends, corners, point budget and threads. One frozen object, checked once, shared by every
function that smooths (``subdivide``, ``subdivide_many``, ``smooth`` and the CLI).

>>> from circlecut import Options
>>> Options(tolerance=1e-3, keep_corners=60)
Options(tolerance=0.001, keep_corners=60.0)
>>> Options(levels=3).with_(keep_ends=False).keep_ends
False
"""

from __future__ import annotations

import dataclasses
import numbers
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _native
from ._checks import as_count, as_levels, as_positive, native_count
from .errors import InputError

DEFAULT_MAX_POINTS: int = _native.thresholds()["DEFAULT_MAX_POINTS"]


@dataclass(frozen=True, repr=False)
class Options:
    """How to smooth: every setting of a call, checked when the object is made.

    Options are immutable; ``with_`` returns a changed copy. Each field is also a keyword of
    ``subdivide``, ``subdivide_many`` and ``smooth``.

    Parameters
    ----------
    levels : int, optional
        Levels of subdivision (1 when nothing else chooses them).
    tolerance : float, optional
        Instead of ``levels``: each input edge refined only as deep as it needs for the curve to lie
        within this distance of the scheme's limit curve (both ways), thinned to the points that
        takes (docs/schemes.md, "Levels by accuracy").
    max_segment : float, optional
        Instead of ``levels``: levels until no edge is longer than this (with ``tolerance``, both
        hold).
    keep_ends : bool, default True
        Open curves start and end at their first and last points.
    keep_corners : float, optional
        Vertices turning by at least this many degrees stay sharp: the curve is cut there into open
        pieces that keep their ends.
    corners : sequence of int, optional
        Vertex indices that stay sharp, likewise.
    max_points : int, default DEFAULT_MAX_POINTS
        The point budget of a call (50 million): a larger output is refused before any work.
    threads : int, optional
        Threads a large level may use (default every core; the result is the same).
    topology : bool, default True
        Documents keep shared borders shared: every boundary that two or more rings or lines share
        is smoothed once, as an arc between the nodes where the sharing starts and stops
        (docs/topology.md).
    snap : float, optional
        Vertices this close count as one when shared borders are found (rounded to a grid of this
        size first; default: only exactly equal vertices are shared).
    on_invalid : {"reduce", "raise", "keep"}, optional
        Where smoothing would make a valid geometry invalid (a ring or line crossing itself or
        another): ``"reduce"`` refines those curves less, down to leaving them as they were;
        ``"raise"`` names the curve; ``"keep"`` keeps what the scheme gives. Default ``"reduce"`` for
        documents, ``"keep"`` for arrays (``subdivide`` gives exactly the levels asked for).

    Raises
    ------
    InputError
        A field out of its range, or ``levels`` given with ``tolerance`` or ``max_segment``.

    Examples
    --------
    >>> import circlecut
    >>> fine = circlecut.Options(tolerance=1e-3, keep_corners=60)
    >>> fine.with_(tolerance=1e-4).tolerance
    0.0001
    >>> circlecut.subdivide([[0, 0], [4, 0], [0, 3]], "lian4", options=fine).shape[1]
    2
    """

    levels: int | None = None
    tolerance: float | None = None
    max_segment: float | None = None
    keep_ends: bool = True
    keep_corners: float | None = None
    corners: tuple[int, ...] | None = field(default=None)
    max_points: int = DEFAULT_MAX_POINTS
    threads: int | None = None
    topology: bool = True
    snap: float | None = None
    on_invalid: str | None = None

    def __post_init__(self) -> None:
        checked: dict[str, Any] = {
            "levels": None if self.levels is None else as_levels(self.levels),
            "tolerance": None if self.tolerance is None else as_positive("tolerance", self.tolerance),
            "max_segment": None if self.max_segment is None else as_positive("max_segment", self.max_segment),
            "keep_ends": _as_bool("keep_ends", self.keep_ends),
            "keep_corners": None if self.keep_corners is None else _as_angle(self.keep_corners),
            "corners": None if self.corners is None else _as_indices(self.corners),
            "max_points": as_count("max_points", self.max_points),
            "threads": None if self.threads is None else as_count("threads", self.threads),
            "topology": _as_bool("topology", self.topology),
            "snap": None if self.snap is None else as_positive("snap", self.snap),
            "on_invalid": None if self.on_invalid is None else _as_choice("on_invalid", self.on_invalid, ON_INVALID),
        }
        if checked["levels"] is not None and (checked["tolerance"] is not None or checked["max_segment"] is not None):
            raise InputError("give levels, or tolerance/max_segment to choose them, not both")
        for name, value in checked.items():
            object.__setattr__(self, name, value)

    @classmethod
    def split(cls, settings: dict[str, Any], options: Options | None = None) -> tuple[Options, dict[str, Any]]:
        """``settings`` as options (on top of ``options``) and the rest, the scheme's parameters."""
        names = {f.name for f in dataclasses.fields(cls)}
        mine = {k: v for k, v in settings.items() if k in names}
        rest = {k: v for k, v in settings.items() if k not in names}
        base = options if options is not None else cls()
        if not isinstance(base, Options):
            raise InputError(f"options must be a circlecut.Options, got {type(base).__name__}")
        return (base.with_(**mine) if mine else base), rest

    def with_(self, **changes: Any) -> Options:
        """A copy with these fields changed.

        Parameters
        ----------
        **changes
            Fields of ``Options`` and their new values, checked again.

        Returns
        -------
        Options
            The changed copy; this object stays as it is.

        Examples
        --------
        >>> import circlecut
        >>> circlecut.Options(levels=2).with_(levels=4).levels
        4
        """
        return dataclasses.replace(self, **changes)

    @property
    def by_accuracy(self) -> bool:
        """Levels chosen by ``tolerance`` or ``max_segment``, curve by curve."""
        return self.tolerance is not None or self.max_segment is not None

    @property
    def level_count(self) -> int:
        """The fixed number of levels (1 when none is given)."""
        return 1 if self.levels is None else self.levels

    def request(self, keep_ends: bool | None = None, *, thin: bool = True) -> _native.Request:
        """The core's request (``circlecut::Request``): depth, ends, budget and threads; ``thin=False``
        keeps every point of a level a tolerance chose (for the arc fitter)."""
        return _native.Request(
            native_count(self.max_points),
            None if self.threads is None else native_count(self.threads),
            self.keep_ends if keep_ends is None else keep_ends,
            self.level_count,
            self.tolerance,
            self.max_segment,
            thin,
        )

    def __repr__(self) -> str:
        changed = [
            f"{f.name}={getattr(self, f.name)!r}"
            for f in dataclasses.fields(self)
            if getattr(self, f.name) != f.default
        ]
        return f"Options({', '.join(changed)})"


def native_request(
    max_points: int,
    threads: int | None,
    keep_ends: bool,
    levels: int | None,
    tolerance: float | None,
    max_segment: float | None,
    thin: bool,
    keep_corners: float | None,
    on_invalid: str,
) -> _native.Request:
    """The core's request of these fields (how a pickled one is made again)."""
    request = _native.Request(max_points, threads, keep_ends, levels, tolerance, max_segment, thin)
    return request.with_plan(keep_corners, on_invalid)


#: What ``on_invalid`` may be.
ON_INVALID = ("reduce", "raise", "keep")


def _as_choice(name: str, value: Any, choices: tuple[str, ...]) -> str:
    if value not in choices:
        raise InputError(f"{name} must be one of {', '.join(repr(c) for c in choices)}, got {value!r}")
    return str(value)


def _as_bool(name: str, value: Any) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise InputError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def _as_angle(value: Any) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real) or not 0 < float(value) <= 180:
        raise InputError(f"keep_corners must be an angle in degrees in (0, 180], got {value!r}")
    return float(value)


def _as_indices(value: Any) -> tuple[int, ...]:
    listed = np.asarray(value)
    if listed.ndim != 1 or (listed.size and listed.dtype.kind not in "iu"):
        raise InputError(f"corners must be a list of vertex indices, got {value!r}"[:120])
    return tuple(int(i) for i in listed.tolist())
