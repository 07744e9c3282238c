"""DXF in and out (optional extra ``circlecut[dxf]``, ezdxf): every curve an ``LWPOLYLINE`` in model
space, its closed flag set for a closed curve. Reading takes the model space's LWPOLYLINEs and 2-D
POLYLINEs; their bulges (arc segments) count by their end points, as curved SVG segments do.
"""

from __future__ import annotations

import io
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
        return fresh(self.curves)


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
        closed = bool(entity.closed)
        if closed and len(points) > 1 and points[0] == points[-1]:
            points.pop()
        curves.append(
            Curve(np.array(points, dtype=np.float64).reshape(-1, 2), closed, where=f"{entity.dxftype()} {handle}")
        )
    if not curves:
        raise FormatError("DXF: no LWPOLYLINE or POLYLINE in the model space")
    return DxfDocument(curves)


def fresh(curves: list[Curve]) -> str:
    """A new DXF (R2010) drawing with one LWPOLYLINE per curve."""
    ezdxf = _ezdxf()
    doc = ezdxf.new("R2010")
    space = doc.modelspace()
    for curve in curves:
        points = np.asarray(curve.points, dtype=np.float64).reshape(-1, 2)
        space.add_lwpolyline(points.tolist(), format="xy", close=bool(curve.closed))
    out = io.StringIO()
    doc.write(out)
    return out.getvalue()
