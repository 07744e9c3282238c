"""The exceptions of circlecut: one class per kind of error the core reports, all of them
``InputError`` (a ``ValueError``) when the input is at fault.

Each carries what the core knew, not text to parse: ``kind`` (the core's name for it), ``index``
(the point or offset at fault, or None), ``curve`` (the curve of a batch, or None) and ``label``
(how a document names the curve: ``"feature 3: Polygon ring 1"``, or None).

>>> import circlecut
>>> try:
...     circlecut.subdivide([[0, 0], [1, float("nan")], [0, 1]], "lian4")
... except circlecut.NonFiniteError as error:
...     print(error.kind, error.index)
non_finite 1

This module imports nothing of circlecut's, so that the native module can raise its classes.
"""

from __future__ import annotations

import copy
import re

#: A ``{field}`` of a message template.
_FIELD = re.compile(r"\{(\w+)\}")


class Located(Exception):
    """What every error of circlecut's carries: ``kind``; the problem in words (``detail``) and, for
    an error of the core, the fields its message is rendered from (``values``, each as text); and
    where it is (``index``, ``curve``, ``label``, ``source``; each None when unknown).

    The message is rendered from them: ``source``, then ``label`` (or ``curve N`` when a batch's
    curve has no label), then ``detail``, joined by ``": "``.
    """

    kind: str = "error"

    def __init__(
        self,
        detail: str = "",
        *,
        index: int | None = None,
        curve: int | None = None,
        label: str | None = None,
        values: dict[str, str] | None = None,
        source: str | None = None,
    ):
        super().__init__(detail)
        self.detail = detail
        self.index = index
        self.curve = curve
        self.label = label
        self.values = dict(values or {})
        self.source = source

    def __str__(self) -> str:
        where = self.label if self.label is not None else None if self.curve is None else f"curve {self.curve}"
        return ": ".join(part for part in (self.source, where, self.detail) if part is not None)

    def __reduce__(self) -> tuple[object, ...]:
        # Every field survives pickling (an error raised in a worker process, e.g. Dask's).
        return _rebuilt, (type(self), self.detail, self.index, self.curve, self.label, self.values, self.source)


def _rebuilt(
    cls: type[Located],
    detail: str,
    index: int | None,
    curve: int | None,
    label: str | None,
    values: dict[str, str],
    source: str | None,
) -> Located:
    return cls(detail, index=index, curve=curve, label=label, values=values, source=source)


class InputError(Located, ValueError):
    """Bad input: the message names the problem and, where there is one, the index."""

    kind = "input"


class NonFiniteError(InputError):
    """A coordinate is NaN or infinite."""

    kind = "non_finite"


class TooFewPointsError(InputError):
    """Fewer points than the topology needs (closed: 3, open: 2)."""

    kind = "too_few_points"


class BadParameterError(InputError):
    """A scheme parameter outside its range."""

    kind = "bad_parameter"


class UnknownParameterError(InputError):
    """A parameter the scheme does not have."""

    kind = "unknown_parameter"


class UnknownSchemeError(InputError):
    """A scheme name that is not in the registry."""

    kind = "unknown_scheme"


class BadRuleError(InputError):
    """A user's rule that cannot be a subdivision rule."""

    kind = "bad_rule"


class TooManyLevelsError(InputError):
    """More levels than the core allows."""

    kind = "too_many_levels"


class OutOfRangeError(InputError):
    """The curve leaves the float64 range."""

    kind = "out_of_range"


class BadOffsetsError(InputError):
    """Offsets that do not cut a batch's coordinates into curves."""

    kind = "bad_offsets"


class BadCornerError(InputError):
    """A corner listed for a curve that is not one of its vertices."""

    kind = "bad_corner"


class BufferLengthError(InputError):
    """An output buffer of the wrong length."""

    kind = "buffer_length"


class TooManyPointsError(InputError):
    """The output would exceed the point budget."""

    kind = "too_many_points"


class BadValueError(InputError):
    """An argument out of its range (a tolerance, say)."""

    kind = "bad_value"


class TooFineError(BadValueError):
    """A tolerance finer than float64 can show on the curve (``FINEST_TOLERANCE`` of its extent)."""

    kind = "too_fine"


class GoalOverBudgetError(TooManyPointsError):
    """A tolerance or ``max_segment`` that the point budget does not reach."""

    kind = "goal_over_budget"


class NotSettlingError(InputError):
    """A tolerance that a curve's levels never reach: they do not settle (the scheme's caveats say
    on which data)."""

    kind = "not_settling"


class CrossingError(InputError):
    """Smoothed, a curve crosses itself or another where its input did not (``on_invalid="raise"``);
    ``values["other_curve"]`` is the other curve, when there is one."""

    kind = "crosses"


class CornersNeedEndsError(InputError):
    """Kept corners asked of an open curve that does not keep its ends (``keep_ends=False``)."""

    kind = "corners_need_ends"


class FormatError(InputError):
    """A document circlecut cannot read: the message names the element, feature or line."""

    kind = "format"


class MissingDependencyError(ImportError):
    """An optional extra is not installed: the message says which (``pip install 'circlecut[dxf]'``)."""

    kind = "missing_dependency"


class AllocationError(Located, MemoryError):
    """The system refused the memory a result needs (the message says how much)."""

    kind = "allocation"


class StoppedError(Located):
    """A call stopped between levels by its caller (Ctrl-C, say)."""

    kind = "interrupted"


class InternalError(Exception):
    """A bug in circlecut (a panic in the core): please report it with the input."""

    kind = "internal"


#: The core's error kinds and their classes; every kind of ``circlecut._native.error_templates()``
#: has one (a test checks it).
KINDS: dict[str, type[Located]] = {
    cls.kind: cls
    for cls in (
        NonFiniteError,
        TooFewPointsError,
        BadParameterError,
        UnknownParameterError,
        UnknownSchemeError,
        BadRuleError,
        TooManyLevelsError,
        OutOfRangeError,
        BadOffsetsError,
        BadCornerError,
        BufferLengthError,
        TooManyPointsError,
        AllocationError,
        BadValueError,
        StoppedError,
        TooFineError,
        GoalOverBudgetError,
        NotSettlingError,
        CrossingError,
        CornersNeedEndsError,
    )
}


def relabel(error: Located, label: str | None, curve: int | None) -> Located:
    """The same error (its class, detail, values and index) about the curve a caller calls
    ``label`` (``curve`` its index there)."""
    placed = copy.copy(error)
    placed.label, placed.curve = label, curve
    return placed


def in_source(error: Located, source: str) -> Located:
    """The same error, in the file (or the setting) ``source``."""
    placed = copy.copy(error)
    placed.source = source
    return placed


def render(template: str, values: dict[str, str]) -> str:
    """``template`` with every ``{field}`` replaced by its text in ``values`` (one left as it is
    when ``values`` lacks it)."""
    return _FIELD.sub(lambda m: values.get(m[1], m[0]), template)


def from_core(kind: str, template: str, values: dict[str, str], index: int | None, curve: int | None) -> Located:
    """The exception for an error of the core (called by the native module): its message is
    rendered from the kind's template and the error's fields."""
    cls = KINDS.get(kind, InputError)
    return cls(render(template, values), index=index, curve=curve, values=values)


__all__ = [
    "AllocationError",
    "BadCornerError",
    "BadOffsetsError",
    "BadParameterError",
    "BadRuleError",
    "BadValueError",
    "BufferLengthError",
    "CornersNeedEndsError",
    "CrossingError",
    "FormatError",
    "GoalOverBudgetError",
    "InputError",
    "InternalError",
    "MissingDependencyError",
    "NonFiniteError",
    "NotSettlingError",
    "OutOfRangeError",
    "StoppedError",
    "TooFewPointsError",
    "TooFineError",
    "TooManyLevelsError",
    "TooManyPointsError",
    "UnknownParameterError",
    "UnknownSchemeError",
]
