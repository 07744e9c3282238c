"""Scheme objects: immutable, named, with parameter values; built-in, linear user rules, or Python
nonlinear rules. ``scheme.with_params(...)`` returns a new scheme. ``scheme(name)`` and
``schemes()`` read the core's registry, the one list of built-in schemes."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _native
from ._checks import as_count, as_levels, as_points, as_real, native_count
from .accuracy import Smoothed, smooth_in_python
from .arcs import ArcSpline, limit
from .errors import BadRuleError, InputError, NonFiniteError
from .options import DEFAULT_MAX_POINTS, Options
from .pipeline import smooth_arrays

#: Every threshold and limit of the core (documented in crates/circlecut/src/thresholds.rs).
THRESHOLDS: dict[str, float] = _native.thresholds()

__all__ = [
    "DEFAULT_MAX_POINTS",
    "THRESHOLDS",
    "LinearScheme",
    "NonlinearScheme",
    "Scheme",
    "registry",
    "scheme",
    "schemes",
]


def registry() -> list[dict[str, Any]]:
    """The core's registry of built-in schemes, the one list the CLI, the TypeScript port and the
    editor show.

    Returns
    -------
    list of dict
        Per scheme: ``name``, ``summary``, ``arity``, ``vertex_slots``, ``linear``,
        ``interpolating``, the circle it ``preserves`` (``"incircle"``, ``"circumcircle"`` or
        ``"none"``), the seed ``equations``, its ``caveats`` (the data it does not suit), its
        ``masks`` (linear schemes, else None) and its ``params``, each with ``name``, ``default``,
        ``range`` and ``doc``.

    Examples
    --------
    >>> import circlecut
    >>> [entry["name"] for entry in circlecut.registry()][:3]
    ['chaikin', 'dlg4', 'quintic']
    >>> next(e for e in circlecut.registry() if e["name"] == "lian4")["preserves"]
    'incircle'
    """
    return _native.registry()


def schemes() -> list[dict[str, Any]]:
    """The built-in schemes: the same list as ``registry()``.

    Returns
    -------
    list of dict
        One entry per scheme, as ``registry()`` describes them.

    Examples
    --------
    >>> import circlecut
    >>> len(circlecut.schemes()) == len(circlecut.registry())
    True
    """
    return registry()


def scheme(name: str, **params: float) -> Scheme:
    """A built-in scheme by name, with these parameters changed.

    Parameters
    ----------
    name : str
        A name from ``schemes()``.
    **params : float
        The scheme's parameters (``kappa`` and ``eps`` for lian4, ``w`` for dlg4, lian3 and
        lian3b), each checked against its range.

    Returns
    -------
    Scheme
        The immutable scheme object.

    Raises
    ------
    UnknownSchemeError
        A name that is not in the registry (the message lists the known ones).
    UnknownParameterError, OutOfRangeError
        A parameter the scheme does not take, or a value outside its range.

    Examples
    --------
    >>> import circlecut
    >>> circlecut.scheme("lian4", kappa=0.9)
    Scheme('lian4', kappa=0.9, eps=1e-12)
    """
    if not isinstance(name, str):
        raise InputError(f"scheme name must be a string, got {name!r}")
    # Every scheme's name is ASCII; a lone surrogate could not even cross into the core, so the core
    # is asked for the name spelled out, and refuses it in its own words.
    spelled = name if name.isascii() else name.encode("ascii", "backslashreplace").decode("ascii")
    return Scheme(_native.Scheme.named(spelled)).with_params(**params)


def resolve_scheme(
    chosen: Any, levels: int | None, options: Options | None, settings: dict[str, Any]
) -> tuple[Scheme | NonlinearScheme, Options]:
    """The scheme object (a name or an object, with the settings' parameters applied) and the options
    (``options`` with the settings' options and ``levels`` on top)."""
    opts, params = Options.split({**settings, **({} if levels is None else {"levels": levels})}, options)
    if isinstance(chosen, str):
        return scheme(chosen, **params), opts
    if isinstance(chosen, (Scheme, NonlinearScheme)):
        return (chosen.with_params(**params) if params else chosen), opts
    raise InputError(f"scheme must be a name or a scheme object, got {chosen!r}")


class _Subdivision:
    """What every scheme object offers; subclasses define ``_run``, ``_smooth`` and the metadata."""

    __slots__ = ()
    name: str
    arity: int
    vertex_slots: int
    linear: bool
    interpolating: bool
    preserves: str
    #: Whether the core runs the rule itself (else the core asks ``_smooth`` for every batch).
    _rules_in_core: bool = False

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable: use with_params(...) for a changed copy")

    @property
    def params(self) -> dict[str, float]:
        raise NotImplementedError

    def with_params(self, **params: float) -> _Subdivision:
        raise NotImplementedError

    def subdivide(
        self,
        points: ArrayLike,
        levels: int | None = None,
        closed: bool = True,
        *,
        options: Options | None = None,
        **settings: Any,
    ) -> NDArray[np.float64]:
        """This scheme over one polygon or polyline.

        Parameters
        ----------
        points : array_like, shape (n, 2)
            The control polygon.
        levels : int, optional
            Levels of subdivision (1 when neither ``tolerance`` nor ``max_segment`` chooses them).
        closed : bool, default True
            A closed polygon, or an open polyline.
        options : Options, optional
            Settings to start from; keywords in ``settings`` change them.
        **settings
            The settings of ``circlecut.subdivide``.

        Returns
        -------
        ndarray, shape (N, 2)
            The curve, float64.

        Examples
        --------
        >>> import circlecut
        >>> circlecut.scheme("chaikin").subdivide([[0, 0], [4, 0], [0, 4]], 1).tolist()[:2]
        [[1.0, 0.0], [3.0, 0.0]]
        """
        chosen, opts = resolve_scheme(self, levels, options, settings)
        coords, _ = smooth_arrays(chosen, [as_points(points)], np.array([bool(closed)]), opts, single=True)
        return coords

    def arcs(
        self,
        points: ArrayLike,
        tolerance: float,
        closed: bool = True,
        *,
        options: Options | None = None,
        **settings: Any,
    ) -> ArcSpline:
        """This scheme's limit curve of one polygon as circular arcs and segments.

        Parameters
        ----------
        points : array_like, shape (n, 2)
            The control polygon.
        tolerance : float
            The spline lies within this distance of the limit curve.
        closed : bool, default True
            A closed polygon, or an open polyline.
        options : Options, optional
            Settings to start from; keywords in ``settings`` change them.
        **settings
            ``keep_corners``, ``corners``, ``keep_ends`` and the other settings of ``subdivide``.

        Returns
        -------
        ArcSpline
            Tangent-continuous except at kept corners.

        Examples
        --------
        >>> import circlecut
        >>> circle = circlecut.scheme("lian4").arcs([[0, 0], [4, 0], [0, 3]], 1e-6)
        >>> circle  # the triangle's incircle, as two half circles
        <ArcSpline: 2 arcs, 0 segments, closed>
        >>> circle.radii.round(9).tolist()
        [1.0, 1.0]
        """
        chosen, opts = resolve_scheme(self, None, options, {**settings, "tolerance": tolerance})
        return limit(chosen, as_points(points), bool(closed), opts)

    def min_points(self, *, closed: bool = True, keep_ends: bool = True) -> int:
        """The fewest points a polygon needs.

        Parameters
        ----------
        closed : bool, default True
            A closed polygon, or an open polyline.
        keep_ends : bool, default True
            Whether an open polyline keeps its ends.

        Returns
        -------
        int
            3 closed, 2 open, more open for a scheme of a high degree.

        Examples
        --------
        >>> import circlecut
        >>> circlecut.scheme("lian4").min_points(closed=False)
        2
        """
        return int(self._layout.min_points(bool(closed), bool(keep_ends)))

    def level_sizes(
        self, n: int, levels: int, *, closed: bool = True, keep_ends: bool = True, max_points: int = DEFAULT_MAX_POINTS
    ) -> list[int]:
        """The point counts of levels 0 to ``levels``, without making them.

        Parameters
        ----------
        n : int
            The control polygon's points.
        levels : int
            The last level.
        closed : bool, default True
            A closed polygon, or an open polyline.
        keep_ends : bool, default True
            Whether an open polyline keeps its ends.
        max_points : int, default DEFAULT_MAX_POINTS
            The point budget.

        Returns
        -------
        list of int
            ``levels + 1`` counts, the input's first: the size of an ``out=`` buffer is the last.

        Raises
        ------
        TooManyPointsError
            A level over the point budget.

        Examples
        --------
        >>> import circlecut
        >>> circlecut.scheme("lian4").level_sizes(4, 3)
        [4, 8, 16, 32]
        """
        request = Options(keep_ends=keep_ends, max_points=max_points).request()
        sizes: list[int] = self._layout.level_sizes(
            native_count(as_count("n", n)), as_levels(levels), bool(closed), request
        )
        return sizes

    def step(self, points: ArrayLike, closed: bool = True, *, keep_ends: bool = True) -> NDArray[np.float64]:
        """One level of subdivision.

        Parameters
        ----------
        points : array_like, shape (n, 2)
            The control polygon.
        closed : bool, default True
            A closed polygon, or an open polyline.
        keep_ends : bool, default True
            Whether an open polyline keeps its ends.

        Returns
        -------
        ndarray, shape (N, 2)
            The next level, float64.

        Examples
        --------
        >>> import circlecut
        >>> circlecut.scheme("chaikin").step([[0, 0], [4, 0]], closed=False).tolist()
        [[0.0, 0.0], [1.0, 0.0], [3.0, 0.0], [4.0, 0.0]]
        """
        return self._run(as_points(points), 1, bool(closed), Options(keep_ends=keep_ends).request())

    def info(self) -> dict[str, Any]:
        """What the scheme is.

        Returns
        -------
        dict
            ``name``, ``arity``, ``vertex_slots``, ``linear``, ``interpolating``, ``preserves`` and
            the parameter values (``params``).

        Examples
        --------
        >>> import circlecut
        >>> circlecut.NonlinearScheme("mid", 2, lambda a, p, q, b: p, vertex_slots=1).info()["arity"]
        2
        """
        return {
            "name": self.name,
            "arity": self.arity,
            "vertex_slots": self.vertex_slots,
            "linear": self.linear,
            "interpolating": self.interpolating,
            "preserves": self.preserves,
            "params": self.params,
        }

    @property
    def _layout(self) -> Any:
        raise NotImplementedError

    def _run(
        self,
        points: NDArray[np.float64],
        levels: int,
        closed: bool,
        request: _native.Request,
        progress: Callable[[int, int], None] | None = None,
    ) -> NDArray[np.float64]:
        raise NotImplementedError

    def _smooth(
        self,
        coords: NDArray[np.float64],
        offsets: NDArray[np.int64],
        closed: NDArray[np.bool_],
        request: _native.Request,
        ceilings: NDArray[np.int64] | None = None,
    ) -> Smoothed:
        """A whole ragged batch as ``request`` says (``circlecut::smooth_many``): the curves, their
        offsets, and each curve's level and bound on its distance to the limit curve; ``ceilings`` caps
        each curve's level. A user's numpy rule runs here in Python (``accuracy.smooth_in_python``)."""
        return smooth_in_python(self, coords, offsets, closed, request, ceilings)

    def __repr__(self) -> str:
        args = "".join(f", {k}={v!r}" for k, v in self.params.items())
        return f"{type(self).__name__}({self.name!r}{args})"


class Scheme(_Subdivision):
    """A scheme run by the native core: a built-in one or a linear rule of the user's.

    Made by ``circlecut.scheme(name)`` or ``circlecut.LinearScheme``, not by hand. Immutable:
    ``with_params`` returns a changed copy; equal schemes hash alike, and a scheme pickles by what
    makes it (for worker processes).

    Parameters
    ----------
    native : circlecut._native.Scheme
        The core's scheme object.

    Examples
    --------
    >>> import circlecut
    >>> lian4 = circlecut.scheme("lian4")
    >>> lian4.with_params(kappa=0.5) == lian4
    False
    >>> lian4.name, lian4.arity, lian4.preserves
    ('lian4', 2, 'incircle')
    """

    __slots__ = ("_core",)
    _rules_in_core = True
    _core: _native.Scheme

    def __init__(self, native: _native.Scheme):
        object.__setattr__(self, "_core", native)

    @property
    def _layout(self) -> _native.Scheme:
        return self._core

    name = property(lambda self: self._core.name)
    arity = property(lambda self: self._core.arity)
    vertex_slots = property(lambda self: self._core.vertex_slots, doc="points attached to each vertex")
    linear = property(lambda self: self._core.linear)
    interpolating = property(lambda self: self._core.interpolating)
    preserves = property(lambda self: self._core.preserves, doc="'incircle', 'circumcircle' or 'none'")
    rules = property(lambda self: self._core.rules, doc="masks [(offset, weight), ...] per slot, or None")

    @property
    def params(self) -> dict[str, float]:
        return dict(self._core.params)

    def with_params(self, **params: float) -> Scheme:
        """A copy with these parameters changed.

        Parameters
        ----------
        **params : float
            The scheme's parameters, each checked against its range.

        Returns
        -------
        Scheme
            The changed copy; this scheme stays as it is.

        Raises
        ------
        UnknownParameterError, OutOfRangeError
            A parameter the scheme does not take, or a value outside its range.

        Examples
        --------
        >>> import circlecut
        >>> circlecut.scheme("lian4").with_params(kappa=0.5).params["kappa"]
        0.5
        """
        native = self._core
        for key, value in params.items():
            if key not in dict(native.params):
                native.with_param(key, 0.0)  # the core's own error for a name it does not know
            native = native.with_param(key, as_real(self.name, key, value))
        return Scheme(native)

    def info(self) -> dict[str, Any]:
        """What the scheme is, from the registry.

        Returns
        -------
        dict
            A built-in scheme's registry entry (summary, equations, caveats, parameter ranges and
            docs) with this scheme's ``values``; for a user's linear scheme, the same fields as far
            as known, with its ``rules``.

        Examples
        --------
        >>> import circlecut
        >>> circlecut.scheme("lian4", kappa=0.9).info()["values"]["kappa"]
        0.9
        """
        if self._core.builtin:
            entry = next(d for d in _native.registry() if d["name"] == self.name)
            return {**entry, "values": self.params}
        return {**super().info(), "rules": self.rules, "caveats": []}

    def _run(
        self,
        points: NDArray[np.float64],
        levels: int,
        closed: bool,
        request: _native.Request,
        progress: Callable[[int, int], None] | None = None,
    ) -> NDArray[np.float64]:
        return self._core.subdivide(points, levels, closed, request, progress)

    def _smooth(
        self,
        coords: NDArray[np.float64],
        offsets: NDArray[np.int64],
        closed: NDArray[np.bool_],
        request: _native.Request,
        ceilings: NDArray[np.int64] | None = None,
    ) -> Smoothed:
        return self._core.smooth_many(coords, offsets, closed, request, ceilings)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scheme) and self._core == other._core

    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]:
        # Pickled by what makes it (for worker processes, e.g. Dask's): its name and parameters, or
        # a user's linear rules.
        if self._core.builtin:
            return _named, (self.name, self.params)
        return _linear, (self.arity, self.rules, self.vertex_slots, self.name)

    def __hash__(self) -> int:
        return hash(self._core)


def _named(name: str, params: dict[str, float]) -> Scheme:
    return scheme(name, **params)


def _linear(arity: int, rules: Any, vertex_slots: int, name: str) -> Scheme:
    return LinearScheme(arity, rules, vertex_slots=vertex_slots, name=name)


def LinearScheme(arity: int, rules: Any, *, vertex_slots: int | None = None, name: str = "linear") -> Scheme:
    """A linear scheme from data, run by the native kernel.

    Parameters
    ----------
    arity : int
        Points made per input vertex and level.
    rules : sequence of sequence of (int, float)
        One mask per output slot: ``(offset, weight)`` pairs with offsets relative to vertex
        ``P_k``. Each mask's weights must sum to 1.
    vertex_slots : int, optional
        The first slots, attached to the vertex; the rest lie on edge ``E_k`` in order. By default
        the leading slots centred on the vertex are counted.
    name : str, default "linear"
        How the scheme is named in errors and ``info()``.

    Returns
    -------
    Scheme
        A scheme like the built-in linear ones.

    Raises
    ------
    BadRuleError
        Masks that are not pairs, weights that do not sum to 1, offsets beyond the kernel's reach.

    Examples
    --------
    >>> import circlecut
    >>> chaikin = circlecut.LinearScheme(2, [[(0, 0.75), (1, 0.25)], [(0, 0.25), (1, 0.75)]])
    >>> chaikin.subdivide([[0, 0], [4, 0], [4, 4]]).tolist()[:2]
    [[1.0, 0.0], [3.0, 0.0]]
    """
    try:
        masks = [[(int(offset), float(weight)) for offset, weight in mask] for mask in rules]
    except (TypeError, ValueError, OverflowError) as exc:
        raise BadRuleError(f"invalid linear rule: rules must be lists of (offset, weight) pairs ({exc})") from None
    for slot, mask in enumerate(masks):
        for offset, _ in mask:
            if not -(2**31) <= offset < 2**31:
                raise BadRuleError(f"invalid linear rule: slot {slot}: offset {offset} is beyond ±32")
    if vertex_slots is not None:
        vertex_slots = as_count("vertex_slots", vertex_slots)
    return Scheme(_native.Scheme.from_rules(str(name), as_count("arity", arity), masks, vertex_slots))


def _nonlinear(
    name: str,
    arity: int,
    rule: Callable[..., Any],
    vertex_slots: int,
    params: dict[str, float],
    interpolating: bool,
    preserves: str,
) -> NonlinearScheme:
    return NonlinearScheme(
        name, arity, rule, vertex_slots=vertex_slots, params=params, interpolating=interpolating, preserves=preserves
    )


class NonlinearScheme(_Subdivision):
    """A nonlinear rule written in Python, vectorised over every neighbourhood of a level.

    Open polygons get mirror phantom ends as the built-in nonlinear schemes do; the last vertex's
    points come from a row whose ``q`` and ``following`` are phantoms.

    Parameters
    ----------
    name : str
        How the scheme is named in errors and ``info()``.
    arity : int
        Points made per input vertex and level (at least 2).
    rule : callable
        ``rule(prev, p, q, following, **params)`` gets four ``(m, 2)`` arrays, row ``k`` being
        ``P_{k-1}, P_k, P_{k+1}, P_{k+2}`` around edge ``E_k``, and returns an ``(m, arity, 2)``
        array: per row the ``vertex_slots`` points attached to ``P_k``, then the points on ``E_k``.
        A rule defined at module level pickles (for worker processes); a lambda does not.
    vertex_slots : int, default 0
        Slots attached to the vertex (fewer than ``arity``).
    params : dict of str to float, optional
        The rule's parameters and their values, passed to it as keywords.
    interpolating : bool, default False
        Whether the rule keeps the input's points.
    preserves : str, default "none"
        The circle it reproduces: ``"incircle"``, ``"circumcircle"`` or ``"none"``.

    Raises
    ------
    InputError
        An arity below 2, too many vertex slots, a rule that is not callable.

    Examples
    --------
    >>> import numpy as np, circlecut
    >>> midpoints = circlecut.NonlinearScheme("mid", 2, lambda a, p, q, b: np.stack([p, (p + q) / 2], 1),
    ...                                       vertex_slots=1)
    >>> midpoints.subdivide([[0, 0], [2, 0], [2, 2]]).tolist()[:2]
    [[0.0, 0.0], [1.0, 0.0]]
    """

    __slots__ = ("_params", "_rule", "_sizes", "arity", "interpolating", "name", "preserves", "vertex_slots")
    _rule: Callable[..., Any]
    _params: dict[str, float]
    _sizes: _native.Scheme

    linear = False

    def __init__(
        self,
        name: str,
        arity: int,
        rule: Callable[..., Any],
        *,
        vertex_slots: int = 0,
        params: dict[str, float] | None = None,
        interpolating: bool = False,
        preserves: str = "none",
    ):
        arity, vertex_slots = as_count("arity", arity), as_count("vertex_slots", vertex_slots)
        if arity < 2 or vertex_slots >= arity:
            raise InputError(f"{name}: need arity >= 2 and vertex_slots < arity, got {arity} and {vertex_slots}")
        if not callable(rule):
            raise InputError(f"{name}: rule must be callable, got {rule!r}")
        fields = {
            "name": str(name),
            "arity": arity,
            "vertex_slots": vertex_slots,
            "interpolating": bool(interpolating),
            "preserves": str(preserves),
            "_rule": rule,
            "_params": {k: as_real(name, k, v) for k, v in (params or {}).items()},
            # Level sizes follow from arity and vertex slots alone: a native stand-in with the same
            # layout computes them, and the budget check, exactly as for the built-in schemes.
            "_sizes": _native.Scheme.from_rules(str(name), arity, [[(0, 1.0)]] * arity, vertex_slots),
        }
        for key, value in fields.items():
            object.__setattr__(self, key, value)

    @property
    def params(self) -> dict[str, float]:
        return dict(self._params)

    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]:
        # Made again from its fields (the native layout is not pickled): for Dask workers and process
        # pools. The rule itself pickles as Python pickles functions: by name, so not a lambda.
        fields = (
            self.name,
            self.arity,
            self._rule,
            self.vertex_slots,
            self._params,
            self.interpolating,
            self.preserves,
        )
        return _nonlinear, fields

    @property
    def _layout(self) -> _native.Scheme:
        return self._sizes

    def with_params(self, **params: float) -> NonlinearScheme:
        """A copy with these parameters changed.

        Parameters
        ----------
        **params : float
            Values for parameters the scheme was made with.

        Returns
        -------
        NonlinearScheme
            The changed copy; this scheme stays as it is.

        Examples
        --------
        >>> import numpy as np, circlecut
        >>> def toward(a, p, q, b, t=0.5):
        ...     return np.stack([p, p + t * (q - p)], 1)
        >>> circlecut.NonlinearScheme("toward", 2, toward, vertex_slots=1, params={"t": 0.5}).with_params(t=0.25).params
        {'t': 0.25}
        """
        unknown = sorted(set(params) - set(self._params))
        if unknown:
            known = ", ".join(self._params) or "no parameters"
            raise InputError(f"{self.name} has no parameter {unknown[0]!r} (it takes: {known})")
        return NonlinearScheme(
            self.name,
            self.arity,
            self._rule,
            vertex_slots=self.vertex_slots,
            params={**self._params, **params},
            interpolating=self.interpolating,
            preserves=self.preserves,
        )

    def _run(
        self,
        points: NDArray[np.float64],
        levels: int,
        closed: bool,
        request: _native.Request,
        progress: Callable[[int, int], None] | None = None,
    ) -> NDArray[np.float64]:
        self._sizes.level_sizes(len(points), levels, closed, request)
        for level in range(levels):
            points = self._level(points, closed, request, level)
            if progress is not None:
                progress(level + 1, levels)
        return points.copy() if levels == 0 else points

    def _level(
        self, points: NDArray[np.float64], closed: bool, request: _native.Request, level: int
    ) -> NDArray[np.float64]:
        n, v = len(points), self.vertex_slots
        ext = _native.padded(points, closed, 1, 2, True)  # ext[i + 1] = P_i, i = -1 .. n + 1
        rows = n if closed else n - 1
        new = self._apply(ext, rows, level)
        if closed:
            return new
        last = self._apply(ext[n - 1 :], 1, level).reshape(1, self.arity, 2)[:, :v].reshape(-1, 2)
        out = np.concatenate([new, last])
        keep_ends = request.keep_ends
        if keep_ends and v == 0:
            out = np.concatenate([points[:1], out, points[-1:]])
        elif keep_ends:
            out[0], out[-1] = points[0], points[-1]
        return out

    def _apply(self, ext: NDArray[np.float64], rows: int, level: int) -> NDArray[np.float64]:
        windows = [np.ascontiguousarray(ext[j : j + rows]) for j in range(4)]
        new = np.asarray(self._rule(*windows, **self._params), dtype=np.float64)
        if new.shape != (rows, self.arity, 2):
            raise InputError(f"{self.name}: the rule returned shape {new.shape}, expected ({rows}, {self.arity}, 2)")
        bad = np.flatnonzero(~np.isfinite(new).all(axis=2).ravel())
        if bad.size:
            raise NonFiniteError(
                f"{self.name}: the rule returned a non-finite point at level {level}, output index {bad[0]}",
                index=int(bad[0]),
            )
        return new.reshape(-1, 2)
