"""DXF in and out (optional extra ``circlecut[dxf]``, ezdxf): every curve an ``LWPOLYLINE`` in model
space, its closed flag set for a closed curve. Reading takes the model space's LWPOLYLINEs and 2-D
POLYLINEs; their bulges (arc segments) count by their end points, as curved SVG segments do.
"""

from __future__ import annotations

import io
import math
from typing import Any

import numpy as np

from ..document import Curve, Document
from ..errors import FormatError, MissingDependencyError


def _ezdxf() -> Any:
    try:
        import ezdxf
    except ImportError:
        raise MissingDependencyError("DXF needs the optional extra: pip install 'circlecut[dxf]' (ezdxf)") from None
    return ezdxf


class DxfDocument(Document):
    """A DXF drawing read for its polylines, written back as a new drawing of them."""

    format = "dxf"

    def write(self) -> str:
        return write_curves(self.curves)

    def write_with(self, entities: bool) -> str:
        return write_curves(self.curves, entities)


def read(text: str) -> DxfDocument:
    """The polylines of a DXF drawing's model space, in file order."""
    ezdxf = _ezdxf()
    try:
        doc = ezdxf.read(io.StringIO(text))
    except Exception as exc:  # ezdxf raises DXFStructureError, DXFVersionError, ValueError …
        raise FormatError(f"DXF: cannot read the drawing ({type(exc).__name__}: {exc})"[:200]) from None
    curves = []
    for entity in doc.modelspace().query("LWPOLYLINE POLYLINE"):
        handle = entity.dxf.handle
        if entity.dxftype() == "LWPOLYLINE":
            points = [list(p) for p in entity.get_points("xy")]
        elif entity.is_2d_polyline:
            points = [[v.dxf.location.x, v.dxf.location.y] for v in entity.vertices]
        else:
            raise FormatError(f"DXF: POLYLINE {handle} is a 3-D polyline or mesh; circlecut smooths 2-D curves")
        closed = bool(entity.closed if entity.dxftype() == "LWPOLYLINE" else entity.is_closed)
        if closed and len(points) > 1 and points[0] == points[-1]:
            points.pop()
        curves.append(
            Curve(np.array(points, dtype=np.float64).reshape(-1, 2), closed, where=f"{entity.dxftype()} {handle}")
        )
    if not curves:
        raise FormatError("DXF: no LWPOLYLINE or POLYLINE in the model space")
    return DxfDocument(curves)


#: DXF's ``$INSUNITS`` codes of the units circlecut writes (the G-code's ``--units``).
INSUNITS = {"mm": 4, "in": 1}


def write_curves(curves: list[Curve], entities: bool = False, units: str = "mm") -> str:
    """A new DXF (R2010) drawing with one LWPOLYLINE per curve; a curve with arcs (``Curve.arcs``)
    has a bulge at each vertex where an arc starts (``tan(sweep / 4)``), or with ``entities`` is
    drawn as ARC and LINE entities instead. Its ``$INSUNITS`` says ``units`` (mm or in), as the
    G-code of the same curves does."""
    if units not in INSUNITS:
        raise FormatError(f"DXF units must be mm or in, got {units!r}")
    ezdxf = _ezdxf()
    doc = ezdxf.new("R2010", units=INSUNITS[units])
    space = doc.modelspace()
    for curve in curves:
        spline = curve.arcs
        if spline is not None and len(spline):
            if entities:
                _entities(space, spline)
                continue
            vertices = [(x, y, 0.0, 0.0, b) for (x, y), b in zip(spline.starts.tolist(), spline.bulges.tolist())]
            if not spline.closed:
                vertices.append((*spline.ends[-1].tolist(), 0.0, 0.0, 0.0))
            space.add_lwpolyline(vertices, format="xyseb", close=spline.closed)
            continue
        points = np.asarray(curve.points, dtype=np.float64).reshape(-1, 2)
        space.add_lwpolyline(points.tolist(), format="xy", close=bool(curve.closed))
    out = io.StringIO()
    doc.write(out)
    return out.getvalue()


def _entities(space: Any, spline: Any) -> None:
    """ARC entities (counter-clockwise from start to end angle, in degrees) and LINE entities."""
    for k in range(len(spline)):
        start, end = spline.starts[k], spline.ends[k]
        if not spline.is_arc[k]:
            space.add_line(tuple(start), tuple(end))
            continue
        centre, radius = spline.centres[k], float(spline.radii[k])
        a = math.degrees(math.atan2(*(start - centre)[::-1]))
        b = math.degrees(math.atan2(*(end - centre)[::-1]))
        if spline.sweeps[k] < 0:  # clockwise: the same arc, counter-clockwise from its end
            a, b = b, a
        space.add_arc(tuple(centre), radius, a, b)
