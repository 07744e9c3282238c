"""circlecut: curves in the plane by subdivision.

Lian's circular-invariant 4-point corner-cutting scheme (``lian4``) turns every polygon that has an
incircle into exactly that circle, and falls back to Chaikin's rule where the data is not locally
convex; the classic linear schemes and the other nonlinear schemes of the paper run beside it.

>>> import circlecut
>>> curve = circlecut.subdivide([[0, 0], [4, 0], [1, 3]], "lian4", levels=6)
>>> curve.shape
(192, 2)

The API (each has its own ``help``):

- ``subdivide(points, scheme, levels, ...)``: one curve, an ``(n, 2)`` float64 array out; levels
  by count, or by ``tolerance`` (within it of the limit curve) or ``max_segment``.
- ``subdivide_many(coords, offsets, scheme, levels, ...)``: a ragged batch of curves in one call.
- ``smooth(data, scheme, ...)``: a document of any kind (GeoJSON, shapely, GeoDataFrame, a
  ``formats`` document) smoothed whole, shared borders kept.
- ``scheme(name, **params)``, ``schemes()``, ``registry()``: the schemes, immutable and with their
  metadata; ``LinearScheme`` and ``NonlinearScheme`` for rules of your own.
- ``Options``: every setting of a call (levels, tolerance, corners, budget, threads, validity).
- ``arcs``: the limit curve as circular arcs and segments (``ArcSpline``), for CAM and CAD.
- Errors: ``InputError`` (a ``ValueError``) and one subclass per kind of problem, in
  ``circlecut.errors``; ``MissingDependencyError`` for an optional extra; ``InternalError``.

The package, bottom to top: ``errors``; the native core (``_native``); ``options``, ``subdivision``,
``pipeline`` and ``api`` (arrays in, arrays out); ``document``, ``formats`` and ``integrations``
(files and other libraries' data); ``smoothing`` and ``cli``; ``analysis`` and ``paper`` (measuring
curves, the paper's figures).
"""

from . import arcs
from ._native import __version__
from .api import smooth_curves, subdivide, subdivide_many
from .arcs import ArcSpline
from .errors import (
    AllocationError,
    BadCornerError,
    BadOffsetsError,
    BadParameterError,
    BadRuleError,
    BufferLengthError,
    CornersNeedEndsError,
    CrossingError,
    FormatError,
    GoalOverBudgetError,
    InputError,
    InternalError,
    MissingDependencyError,
    NonFiniteError,
    NotSettlingError,
    OutOfRangeError,
    TooFewPointsError,
    TooFineError,
    TooManyLevelsError,
    TooManyPointsError,
    UnknownParameterError,
    UnknownSchemeError,
)
from .options import DEFAULT_MAX_POINTS, Options
from .smoothing import smooth
from .subdivision import THRESHOLDS, LinearScheme, NonlinearScheme, Scheme, registry, scheme, schemes

__all__ = [
    "DEFAULT_MAX_POINTS",
    "THRESHOLDS",
    "AllocationError",
    "ArcSpline",
    "BadCornerError",
    "BadOffsetsError",
    "BadParameterError",
    "BadRuleError",
    "BufferLengthError",
    "CornersNeedEndsError",
    "CrossingError",
    "FormatError",
    "GoalOverBudgetError",
    "InputError",
    "InternalError",
    "LinearScheme",
    "MissingDependencyError",
    "NonFiniteError",
    "NonlinearScheme",
    "NotSettlingError",
    "Options",
    "OutOfRangeError",
    "Scheme",
    "TooFewPointsError",
    "TooFineError",
    "TooManyLevelsError",
    "TooManyPointsError",
    "UnknownParameterError",
    "UnknownSchemeError",
    "__version__",
    "arcs",
    "registry",
    "scheme",
    "schemes",
    "smooth",
    "smooth_curves",
    "subdivide",
    "subdivide_many",
]
