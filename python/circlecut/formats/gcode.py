"""G-code out (``.gcode``, ``.nc``): every curve cut once, arcs as ``G2``/``G3`` with ``I``/``J`` centre
offsets, segments as ``G1`` (and so are arcs too small or too straight for a controller:
``SMALLEST_RADIUS``, ``SMALLEST_SWEEP``). A program of the XY plane (``G17``), absolute coordinates (``G90``), in
millimetres (``G21``) or inches (``G20``) as the drawing's units are: for each curve a rapid move up
to the safe height and over to its start, a feed down to the cutting depth, the cut, and back up;
a closed curve ends exactly where it starts. Written, not read.
"""

from __future__ import annotations

import math
import unicodedata
from dataclasses import dataclass

import numpy as np

from ..arcs import WRITTEN_SHARE
from ..document import Curve, Document
from ..errors import FormatError

UNITS = {"mm": "G21", "in": "G20"}
#: The smallest step the program writes by default (six decimals: a nanometre in millimetres) and
#: the largest size: beyond it a float64 no longer holds the six decimals. A program written within
#: a tolerance takes more decimals where the tolerance needs them (``Machine.decimals``), and its
#: largest size shrinks as much.
RESOLUTION = 1e-6
LARGEST = 1e9
#: Significant digits a float64 holds in every case: a number written with ``d`` decimals must be
#: below ``10 ** (DIGITS - d)``.
DIGITS = 15
#: Arcs a controller refuses or runs wrongly are written as ``G1`` to their end instead. Below this
#: radius LinuxCNC reports "Zero-radius arc" (0.00127 mm, 0.00005 in); the chord leaves the arc by
#: less than the radius.
SMALLEST_RADIUS = {"mm": 0.00127, "in": 0.00005}
#: Below this sweep (radians) an arc is all but straight, and its centre lies far beyond the path:
#: LinuxCNC's planner and grbl's float32 make long or full circles of it. The chord leaves the arc
#: by at most sweep / 8 of its length: 1.25e-7 of it.
SMALLEST_SWEEP = 1e-6


@dataclass(frozen=True)
class Machine:
    """How the program moves: the drawing's ``units`` (``mm`` or ``in``), the cutting ``feed`` (units
    per minute), the safe height ``z_safe`` and the cutting depth ``z_cut``, and the comment on top.

    ``tolerance``: the arcs' tolerance (``arcs=True, tolerance=T``). The arcs keep ``WRITTEN_SHARE``
    of it for the program (circlecut.arcs): half of that for rounding (the decimals, at least six,
    are as many as keep the path within it: a written arc's start, end and centre each move by at
    most half a unit of the last decimal), and half for arcs written as lines (an arc whose
    sagitta is below it is a ``G1``)."""

    units: str = "mm"
    feed: float = 600.0
    z_safe: float = 5.0
    z_cut: float = -1.0
    header: str = "circlecut"
    tolerance: float | None = None

    def __post_init__(self) -> None:
        if self.units not in UNITS:
            raise FormatError(f"G-code units must be mm or in, got {self.units!r}")
        for name in ("feed", "z_safe", "z_cut"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise FormatError(f"G-code {name.replace('_', '-')} must be a finite number, got {value!r}")
            if abs(value) > LARGEST:
                raise FormatError(f"G-code {name.replace('_', '-')} must be at most {LARGEST:g} in size, got {value:g}")
        if self.tolerance is not None and not (
            isinstance(self.tolerance, (int, float)) and math.isfinite(self.tolerance) and self.tolerance > 0
        ):
            raise FormatError(f"G-code tolerance must be a finite number > 0, got {self.tolerance!r}")
        if self.decimals > DIGITS:
            raise FormatError(
                f"G-code within {self.tolerance:g} would need {self.decimals} decimals; a float64 holds {DIGITS} digits"
            )
        if not self.feed >= RESOLUTION:
            raise FormatError(f"G-code feed must be at least {RESOLUTION:g} (six decimals), got {self.feed!r}")
        if not float(self.number(self.z_safe)) > float(self.number(self.z_cut)):
            raise FormatError(
                f"G-code z-safe ({self.z_safe:g}) must be above z-cut ({self.z_cut:g}) as written, "
                f"to {self.decimals} decimals"
            )

    @property
    def decimals(self) -> int:
        """The decimals of the program's numbers: six, or as many as its tolerance needs. A written
        arc's end, its start (the previous end) and its centre (the start plus ``I``, ``J``) each move
        by at most ``√2/2 · 10^-d`` and the controller's radius by the sum; the path, by at most
        ``3 · 10^-d``: that must stay within the half of the written share kept for rounding."""
        if self.tolerance is None:
            return 6
        return max(6, math.ceil(math.log10(3 / self.rounding)))

    @property
    def rounding(self) -> float:
        """How far rounding may move the path: half the written share of the tolerance."""
        return WRITTEN_SHARE * float(self.tolerance or 0) / 2

    @property
    def largest(self) -> float:
        """The largest size a float64 holds to the program's decimals."""
        return min(LARGEST, 10.0 ** (DIGITS - self.decimals))

    def number(self, value: float) -> str:
        """``value`` to the program's decimals, trailing zeros dropped."""
        text = f"{float(value):.{self.decimals}f}".rstrip("0").rstrip(".")
        return "0" if text in ("-0", "") else text


def _comment(text: str) -> str:
    """``text`` as a comment no controller reads a command out of: printable ASCII only (a carriage
    return ends the line on some controllers, and what follows it would run), accents dropped from
    their letters, other characters as ``?``, and brackets for the parentheses that would end it."""
    letters = "".join(c for c in unicodedata.normalize("NFKD", text) if not unicodedata.combining(c))
    safe = "".join(c if " " <= c <= "~" else " " if c.isspace() or ord(c) < 32 else "?" for c in letters)
    return "(" + " ".join(safe.replace("(", "[").replace(")", "]").split()) + ")"


def read(text: str) -> Document:
    raise FormatError("G-code is written, not read: give a drawing (.svg, .dxf), curves (.json, .csv) or a map")


def write_curves(curves: list[Curve], machine: Machine | None = None) -> str:
    """The program cutting every curve, in order."""
    m = machine or Machine()
    n = m.number
    lines = [_comment(m.header), _comment(f"{len(curves)} curves, units {m.units}")]
    if m.tolerance is not None:
        lines.append(
            _comment(
                f"within {m.tolerance:g} of the curves: {m.decimals} decimals, arcs straighter than "
                f"{m.rounding:g} as lines, radii below {SMALLEST_RADIUS[m.units]:g} as lines"
            )
        )
    lines.append(f"G17 G90 {UNITS[m.units]}")
    for index, curve in enumerate(curves):
        spline = curve.arcs
        points = np.asarray(curve.points, dtype=np.float64).reshape(-1, 2)
        name = curve.where or f"curve {index}"
        if not np.isfinite(points).all():
            raise FormatError(f"{name}: a point is not finite")
        if len(points) and np.abs(points).max() > m.largest:
            raise FormatError(
                f"{name}: a point is beyond {m.largest:g} units, more than {m.decimals} decimals can write"
            )
        if len(points) > 1 and np.ptp(points, axis=0).max() < 10.0**-m.decimals:
            raise FormatError(
                f"{name}: the curve is smaller than the program's resolution ({10.0**-m.decimals:g} units)"
            )
        start = spline.starts[0] if spline is not None and len(spline) else (points[0] if len(points) else None)
        if start is None:
            continue
        lines += [
            _comment(curve.where or f"curve {index}"),
            f"G0 Z{n(m.z_safe)}",
            f"G0 X{n(start[0])} Y{n(start[1])}",
            f"G1 Z{n(m.z_cut)} F{n(m.feed)}",
        ]
        if spline is not None:
            radii = spline.radii
            # An arc within the rounding share of its chord is a line (by its sagitta 2 r sin²(θ/4)).
            straight = 2 * np.nan_to_num(radii) * np.sin(np.abs(spline.sweeps) / 4) ** 2 <= m.rounding
            for k in range(len(spline)):
                x, y = spline.ends[k]
                if spline.closed and k == len(spline) - 1:
                    x, y = spline.starts[0]  # the same text as the start: the program closes exactly
                i, j = spline.centres[k] - spline.starts[k] if spline.is_arc[k] else (0.0, 0.0)
                if (
                    spline.is_arc[k]
                    and not (m.tolerance is not None and straight[k])
                    and (n(i), n(j)) != ("0", "0")
                    and abs(spline.sweeps[k]) >= SMALLEST_SWEEP
                    and math.hypot(i, j) >= SMALLEST_RADIUS[m.units]
                ):
                    code = "G3" if spline.sweeps[k] > 0 else "G2"
                    lines.append(f"{code} X{n(x)} Y{n(y)} I{n(i)} J{n(j)}")
                else:
                    lines.append(f"G1 X{n(x)} Y{n(y)}")
        else:
            ring = np.vstack([points, points[:1]]) if curve.closed else points
            lines += [f"G1 X{n(x)} Y{n(y)}" for x, y in ring[1:]]
        lines.append(f"G0 Z{n(m.z_safe)}")
    lines.append("M2")
    return "\n".join(lines) + "\n"
