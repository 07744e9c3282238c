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


class Located(Exception):
    """What every error of circlecut's carries: ``kind``, and where it is (``index``, ``curve``,
    ``label``; each None when unknown)."""

    kind: str = "error"

    def __init__(
        self, message: str = "", *, index: int | None = None, curve: int | None = None, label: str | None = None
    ):
        super().__init__(message)
        self.index = index
        self.curve = curve
        self.label = label

    def __reduce__(self) -> tuple[object, ...]:
        # Where it is survives pickling (an error raised in a worker process, e.g. Dask's).
        return _rebuilt, (type(self), str(self), self.index, self.curve, self.label)


def _rebuilt(cls: type[Located], message: str, index: int | None, curve: int | None, label: str | None) -> Located:
    return cls(message, index=index, curve=curve, label=label)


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
        BufferLengthError,
        TooManyPointsError,
        AllocationError,
        BadValueError,
        StoppedError,
        TooFineError,
        GoalOverBudgetError,
        NotSettlingError,
    )
}


def relabel(error: Located, label: str, curve: int | None = None) -> Located:
    """The same error about the curve a caller calls ``label`` (``curve`` its index there): the
    batch's ``curve N: `` prefix, if any, gives way to the label."""
    message, inner = str(error), error.curve
    if inner is not None and message.startswith(f"curve {inner}: "):
        message = message[len(f"curve {inner}: ") :]
    return type(error)(f"{label}: {message}", index=error.index, curve=curve, label=label)


def from_core(kind: str, message: str, index: int | None, curve: int | None) -> Located:
    """The exception for an error of the core (called by the native module)."""
    cls = KINDS.get(kind, InputError)
    return cls(message, index=index, curve=curve)


__all__ = [
    "AllocationError",
    "BadOffsetsError",
    "BadParameterError",
    "BadRuleError",
    "BadValueError",
    "BufferLengthError",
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
