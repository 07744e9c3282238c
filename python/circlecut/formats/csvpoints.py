"""CSV curves: ``x,y`` rows, a blank line between curves, an optional ``x,y`` header. CSV has no
closed flag: every curve takes the reader's default.

>>> [len(c.points) for c in read("x,y\\n0,0\\n4,0\\n1,3\\n\\n0,0\\n1,1\\n").curves]
[3, 2]
"""

from __future__ import annotations

import csv
import io

import numpy as np

from ..document import Curve, Document
from ..errors import FormatError


class CsvDocument(Document):
    format = "csv"

    def write(self) -> str:
        return write_curves(self.curves)


def read(text: str, default_closed: bool = True) -> CsvDocument:
    curves: list[Curve] = []
    current: list[list[float]] = []
    for number, line in enumerate(text.splitlines(), start=1):
        cells = [c.strip() for c in next(csv.reader([line]))] if line.strip() else []
        if not cells:
            if current:
                curves.append(Curve(current, default_closed))
                current = []
            continue
        if [c.lower() for c in cells] == ["x", "y"] and not current:
            continue
        try:
            if len(cells) != 2:
                raise ValueError
            x, y = float(cells[0]), float(cells[1])
        except ValueError:
            raise FormatError(f"CSV line {number}: expected x,y with two numbers, got {line.strip()[:60]!r}") from None
        current.append([x, y])
    if current:
        curves.append(Curve(current, default_closed))
    if not curves:
        raise FormatError("CSV: no points")
    return CsvDocument(curves)


def write_curves(curves: list[Curve]) -> str:
    out = io.StringIO()
    for i, curve in enumerate(curves):
        if i:
            out.write("\n")
        for x, y in np.asarray(curve.points, dtype=np.float64).reshape(-1, 2).tolist():
            out.write(f"{x!r},{y!r}\n")
    return out.getvalue()
