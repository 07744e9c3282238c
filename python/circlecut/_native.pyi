# The native module (crates/circlecut-py): its functions take checked, C-contiguous float64 arrays;
# circlecut's Python layer makes sure of that. Errors are the classes of circlecut.errors.
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

__version__: str

class Request:
    """A smoothing request (``circlecut::Request``): the point budget, threads (None: every core),
    whether open curves keep their ends, and how deep: ``levels``, or the fewest levels reaching
    ``tolerance`` and/or ``max_segment`` (thinned unless ``thin`` is False)."""

    max_points: int
    threads: int | None
    keep_ends: bool
    levels: int | None
    tolerance: float | None
    max_segment: float | None
    thin: bool
    keep_corners: float | None
    on_invalid: str
    def __init__(
        self,
        max_points: int,
        threads: int | None = None,
        keep_ends: bool = True,
        levels: int | None = None,
        tolerance: float | None = None,
        max_segment: float | None = None,
        thin: bool = True,
    ) -> None: ...
    def with_plan(self, keep_corners: float | None = None, on_invalid: str = "keep") -> Request: ...
    def with_keep_ends(self, keep_ends: bool) -> Request: ...

class Scheme:
    name: str
    arity: int
    vertex_slots: int
    linear: bool
    interpolating: bool
    preserves: str
    builtin: bool
    params: list[tuple[str, float]]
    rules: list[list[tuple[int, float]]] | None
    @staticmethod
    def named(name: str) -> Scheme: ...
    @staticmethod
    def from_rules(
        name: str, arity: int, rules: list[list[tuple[int, float]]], vertex_slots: int | None = None
    ) -> Scheme: ...
    def with_param(self, name: str, value: float) -> Scheme: ...
    def level_sizes(self, n: int, levels: int, closed: bool, request: Request) -> list[int]: ...
    def subdivide(
        self,
        points: NDArray[np.float64],
        levels: int,
        closed: bool,
        request: Request,
        progress: Callable[[int, int], None] | None = None,
        out: NDArray[np.float64] | None = None,
    ) -> NDArray[np.float64]: ...
    def smooth_many(
        self,
        coords: NDArray[np.float64],
        offsets: NDArray[np.int64],
        closed: NDArray[np.bool_],
        request: Request,
        ceilings: NDArray[np.int64] | None = None,
    ) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64], NDArray[np.float64], int]: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...

def registry() -> list[dict[str, Any]]: ...
def error_templates() -> list[tuple[str, str]]: ...
def padded(points: NDArray[np.float64], closed: bool, before: int, after: int, mirror: bool) -> NDArray[np.float64]: ...
def thresholds() -> dict[str, Any]: ...
def simplify(points: NDArray[np.float64], tolerance: float, closed: bool) -> NDArray[np.int64]: ...
def fit_arcs(
    points: NDArray[np.float64], tolerance: float, closed: bool, tangents: NDArray[np.float64] | None = None
) -> NDArray[np.float64]: ...
def fit_level(
    level: NDArray[np.float64], closed: bool, keep_ends: bool, room: float, through: str
) -> tuple[NDArray[np.float64], int]: ...
def touch_points(
    points: NDArray[np.float64], closed: bool, keep_ends: bool
) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
def level_distance(
    coarse: NDArray[np.float64], fine: NDArray[np.float64], arity: int, closed: bool, offset: int
) -> float: ...
def crossings(
    coords: NDArray[np.float64],
    offsets: NDArray[np.int64],
    closed: NDArray[np.bool_],
    groups: NDArray[np.int64],
    changed: NDArray[np.bool_] | None = None,
) -> NDArray[np.int64]: ...

CHUNK_POINTS: int

class Collection:
    def __init__(
        self,
        coords: NDArray[np.float64],
        offsets: NDArray[np.int64],
        closed: NDArray[np.bool_],
        groups: NDArray[np.int64] | None = None,
        corners: NDArray[np.int64] | None = None,
        corner_offsets: NDArray[np.int64] | None = None,
    ) -> None: ...
    @property
    def curves(self) -> int: ...

def smooth_collection(
    scheme: Scheme,
    collection: Collection,
    request: Request,
    runner: tuple[Callable[..., Any], int] | None = None,
    progress: Callable[[float, int], Any] | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64], NDArray[np.float64], int, NDArray[np.int64]]: ...
def turning_degrees(points: NDArray[np.float64], closed: bool) -> NDArray[np.float64]: ...
def corners(
    coords: NDArray[np.float64],
    offsets: NDArray[np.int64],
    closed: NDArray[np.bool_],
    keep_corners: float | None,
    listed: NDArray[np.int64],
    listed_offsets: NDArray[np.int64] | None = None,
) -> tuple[NDArray[np.int64], NDArray[np.int64]]: ...

#: A part's vertex summary: keys (n, 2), junction (n,), neighbours (n, 4), visits (n,).
VertexSummary = tuple[NDArray[np.float64], NDArray[np.bool_], NDArray[np.float64], NDArray[np.int64]]

def vertex_summary(
    coords: NDArray[np.float64],
    offsets: NDArray[np.int64],
    closed: NDArray[np.bool_],
    nearby: NDArray[np.float64] | None = None,
    noded: bool | None = None,
) -> VertexSummary: ...
def shares_a_vertex(coords: NDArray[np.float64], nearby: NDArray[np.float64] | None = None) -> bool: ...
def merge_summaries(
    summaries: list[VertexSummary],
) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]: ...

class Borders:
    def __init__(
        self,
        coords: NDArray[np.float64],
        offsets: NDArray[np.int64],
        closed: NDArray[np.bool_],
        junctions: NDArray[np.float64] | None = None,
        shared: NDArray[np.float64] | None = None,
        nearby: NDArray[np.float64] | None = None,
        noded: bool | None = None,
    ) -> None: ...
    @property
    def coords(self) -> NDArray[np.float64]: ...
    @property
    def offsets(self) -> NDArray[np.int64]: ...
    @property
    def closed(self) -> NDArray[np.bool_]: ...
    @property
    def touches(self) -> bool: ...
    @property
    def use_borders(self) -> NDArray[np.int64]: ...
    @property
    def use_forward(self) -> NDArray[np.bool_]: ...
    @property
    def use_offsets(self) -> NDArray[np.int64]: ...
    @property
    def in_graph(self) -> NDArray[np.bool_]: ...
    def rebuild(
        self, smoothed: NDArray[np.float64], offsets: NDArray[np.int64], closed: NDArray[np.bool_]
    ) -> tuple[NDArray[np.float64], NDArray[np.int64]]: ...

def _panic_for_test() -> None: ...
def exit_on_interrupt(line: str) -> bool: ...
