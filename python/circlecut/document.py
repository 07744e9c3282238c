"""The one model every format reads into and writes from: a ``Document`` holds ``Curve`` objects,
each a polygon to smooth (closed or open) with the label errors call it by. A format's document
also remembers everything else of the file, so that ``write()`` gives the file back with the
curves' current points in place."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray


@dataclass
class Curve:
    """A polygon of a document: ``points`` (an ``(n, 2)`` array or a list of ``[x, y]``), ``closed``,
    other members of its JSON object kept as they are (``extra``), and how errors name it
    (``where``: ``"feature 3: Polygon ring 1"``; None: ``curve i``). Curves of one ``group`` (the
    rings of one polygon) may not cross one another when smoothed; None: a group of its own."""

    points: Any
    closed: bool
    extra: dict[str, Any] = field(default_factory=dict)
    where: str | None = None
    group: int | None = None
    #: The curve as an arc spline (``circlecut.arcs.ArcSpline``), for the formats that write arcs.
    arcs: Any = None

    def array(self) -> NDArray[np.float64]:
        return np.asarray(self.points, dtype=np.float64).reshape(-1, 2)


class Document:
    """A document of some format: its ``curves`` (smoothed in place by ``circlecut.smooth``) and
    ``write()``, the document in its own format with the curves' current points."""

    format: str = ""
    #: Whether the document is a map whose curves share borders (GeoJSON): then they are smoothed
    #: keeping shared borders shared (``Options.topology``).
    shares_borders: bool = False

    def __init__(self, curves: list[Curve]):
        self.curves = curves

    def write(self) -> str:
        raise NotImplementedError

    def chunks(self) -> Iterator[str]:
        """``write()`` in pieces that join to it: a large document is written, and can be stopped,
        piece by piece (a format that makes its text at once gives one piece)."""
        yield self.write()

    def convert(self, fmt: str) -> str | None:
        """The document as text of another format, where it knows better than the curves alone how
        (a topology's objects as GeoJSON features, say); None: the curves as a new document."""
        return None

    def __repr__(self) -> str:
        return f"<{type(self).__name__}: {len(self.curves)} curves>"
