"""``smooth``: a whole document smoothed in one call, the same kind out as in: a ``Document`` of any
format (smoothed in place), a GeoJSON object or its text (a new object), or a Shapely geometry,
array, GeoSeries or GeoDataFrame (see ``circlecut.integrations.shapely``)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .api import SchemeLike, smooth_curves
from .document import Document
from .formats import geojson
from .integrations import shapely as shapely_integration
from .options import Options
from .pipeline import Progress


def smooth(
    data: Any,
    scheme: SchemeLike = "lian4",
    levels: int | None = None,
    *,
    options: Options | None = None,
    progress: Progress | None = None,
    **settings: Any,
) -> Any:
    """Every curve of ``data`` smoothed; the settings are those of ``circlecut.Options`` and the
    scheme's parameters.

    >>> import circlecut
    >>> line = {"type": "LineString", "coordinates": [[0, 0], [1, 1], [2, 0]]}
    >>> len(circlecut.smooth(line, "chaikin", 2)["coordinates"])
    12
    """
    if isinstance(data, Document):
        smooth_curves(
            data.curves, scheme, levels, options=options, progress=progress, shared=data.shares_borders, **settings
        )
        return data
    if _geometries(data):
        return shapely_integration.smooth(data, scheme, levels, options=options, **settings)
    document = geojson.read(data)  # anything else is read as GeoJSON, whose reader names what is wrong
    smooth_curves(document.curves, scheme, levels, options=options, progress=progress, shared=True, **settings)
    return document.result()


def _geometries(data: Any) -> bool:
    """A Shapely geometry, GeoSeries or GeoDataFrame, or a list or object array of geometries."""
    if shapely_integration.is_geometry(data):
        return True
    if (isinstance(data, np.ndarray) and data.dtype == object) or isinstance(data, (list, tuple)):
        return any(shapely_integration.is_geometry(g) for g in data)
    return False
