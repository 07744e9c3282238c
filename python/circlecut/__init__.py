"""circlecut: curves in the plane by subdivision.

Lian's circular-invariant 4-point corner-cutting scheme (``lian4``) turns every polygon that has an
incircle into exactly that circle, and falls back to Chaikin's rule where the data is not locally
convex; the classic linear schemes and the other nonlinear schemes of the paper run beside it.

>>> import circlecut
>>> curve = circlecut.subdivide([[0, 0], [4, 0], [1, 3]], "lian4", levels=6)
>>> curve.shape
(192, 2)
"""

from ._native import InputError, __version__
from ._api import scheme, schemes, subdivide, subdivide_many
from ._scheme import DEFAULT_MAX_POINTS, TOLERANCES, LinearScheme, NonlinearScheme, Scheme

__all__ = [
    "DEFAULT_MAX_POINTS",
    "InputError",
    "LinearScheme",
    "NonlinearScheme",
    "Scheme",
    "TOLERANCES",
    "__version__",
    "scheme",
    "schemes",
    "subdivide",
    "subdivide_many",
]
