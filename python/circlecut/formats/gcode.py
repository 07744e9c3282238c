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

from ..document import Curve, Document
from ..errors import FormatError

UNITS = {"mm": "G21", "in": "G20"}
#: The smallest step the program writes (six decimals: a nanometre in millimetres) and the largest
#: size: beyond it a float64 no longer holds the six decimals.
RESOLUTION = 1e-6
LARGEST = 1e9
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
    per minute), the safe height ``z_safe`` and the cutting depth ``z_cut``, and the comment on top."""

    units: str = "mm"
    feed: float = 600.0
    z_safe: float = 5.0
    z_cut: float = -1.0
    header: str = "circlecut"

    def __post_init__(self) -> None:
        if self.units not in UNITS:
            raise FormatError(f"G-code units must be mm or in, got {self.units!r}")
        for name in ("feed", "z_safe", "z_cut"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise FormatError(f"G-code {name.replace('_', '-')} must be a finite number, got {value!r}")
            if abs(value) > LARGEST:
                raise FormatError(f"G-code {name.replace('_', '-')} must be at most {LARGEST:g} in size, got {value:g}")
        if not self.feed >= RESOLUTION:
            raise FormatError(f"G-code feed must be at least {RESOLUTION:g} (six decimals), got {self.feed!r}")
        if not float(_n(self.z_safe)) > float(_n(self.z_cut)):
            raise FormatError(
                f"G-code z-safe ({self.z_safe:g}) must be above z-cut ({self.z_cut:g}) as written, to six decimals"
            )


def _n(value: float) -> str:
    """Six decimals (a nanometre in millimetres), trailing zeros dropped."""
    text = f"{float(value):.6f}".rstrip("0").rstrip(".")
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
    lines = [_comment(m.header), _comment(f"{len(curves)} curves, units {m.units}"), f"G17 G90 {UNITS[m.units]}"]
    for index, curve in enumerate(curves):
        spline = curve.arcs
        points = np.asarray(curve.points, dtype=np.float64).reshape(-1, 2)
        name = curve.where or f"curve {index}"
        if not np.isfinite(points).all():
            raise FormatError(f"{name}: a point is not finite")
        if len(points) and np.abs(points).max() > LARGEST:
            raise FormatError(f"{name}: a point is beyond {LARGEST:g} units, more than six decimals can write")
        if len(points) > 1 and np.ptp(points, axis=0).max() < RESOLUTION:
            raise FormatError(f"{name}: the curve is smaller than the program's resolution ({RESOLUTION:g} units)")
        start = spline.starts[0] if spline is not None and len(spline) else (points[0] if len(points) else None)
        if start is None:
            continue
        lines += [
            _comment(curve.where or f"curve {index}"),
            f"G0 Z{_n(m.z_safe)}",
            f"G0 X{_n(start[0])} Y{_n(start[1])}",
            f"G1 Z{_n(m.z_cut)} F{_n(m.feed)}",
        ]
        if spline is not None:
            for k in range(len(spline)):
                x, y = spline.ends[k]
                if spline.closed and k == len(spline) - 1:
                    x, y = spline.starts[0]  # the same text as the start: the program closes exactly
                i, j = spline.centres[k] - spline.starts[k] if spline.is_arc[k] else (0.0, 0.0)
                if (
                    spline.is_arc[k]
                    and (_n(i), _n(j)) != ("0", "0")
                    and abs(spline.sweeps[k]) >= SMALLEST_SWEEP
                    and math.hypot(i, j) >= SMALLEST_RADIUS[m.units]
                ):
                    code = "G3" if spline.sweeps[k] > 0 else "G2"
                    lines.append(f"{code} X{_n(x)} Y{_n(y)} I{_n(i)} J{_n(j)}")
                else:
                    lines.append(f"G1 X{_n(x)} Y{_n(y)}")
        else:
            ring = np.vstack([points, points[:1]]) if curve.closed else points
            lines += [f"G1 X{_n(x)} Y{_n(y)}" for x, y in ring[1:]]
        lines.append(f"G0 Z{_n(m.z_safe)}")
    lines.append("M2")
    return "\n".join(lines) + "\n"
