# The native module (crates/circlecut-py): its functions take checked, C-contiguous float64 arrays;
# circlecut's Python layer makes sure of that. Errors are the classes of circlecut.errors.
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

__version__: str

class Run:
    """The point budget, threads (None: every core) and whether open curves keep their ends."""

    max_points: int
    threads: int | None
    keep_ends: bool
    def __init__(self, max_points: int, threads: int | None = None, keep_ends: bool = True) -> None: ...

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
    def level_sizes(self, n: int, levels: int, closed: bool, run: Run) -> list[int]: ...
    def subdivide(
        self,
        points: NDArray[np.float64],
        levels: int,
        closed: bool,
        run: Run,
        progress: Callable[[int, int], None] | None = None,
    ) -> NDArray[np.float64]: ...
    def subdivide_many(
        self,
        coords: NDArray[np.float64],
        offsets: NDArray[np.int64],
        closed: NDArray[np.bool_],
        levels: int,
        run: Run,
    ) -> tuple[NDArray[np.float64], NDArray[np.int64]]: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...

def registry() -> list[dict[str, Any]]: ...
def error_templates() -> list[tuple[str, str]]: ...
def padded(points: NDArray[np.float64], closed: bool, before: int, after: int, mirror: bool) -> NDArray[np.float64]: ...
def tolerances() -> dict[str, Any]: ...
def simplify(points: NDArray[np.float64], tolerance: float, closed: bool) -> NDArray[np.int64]: ...
def fit_arcs(
    points: NDArray[np.float64], tolerance: float, closed: bool, tangents: NDArray[np.float64] | None = None
) -> NDArray[np.float64]: ...
def touch_points(
    points: NDArray[np.float64], closed: bool, keep_ends: bool
) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
def level_distance(
    coarse: NDArray[np.float64], fine: NDArray[np.float64], arity: int, closed: bool, offset: int
) -> float: ...
def crossings(
    coords: NDArray[np.float64], offsets: NDArray[np.int64], closed: NDArray[np.bool_], groups: NDArray[np.int64]
) -> NDArray[np.int64]: ...
def _panic_for_test() -> None: ...
