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
    """Smooth every curve of a document of any kind, shared borders kept.

    Parameters
    ----------
    data : Document or dict or shapely geometry or GeoSeries or GeoDataFrame
        A ``circlecut.formats`` document (smoothed in place), GeoJSON as a dict, or Shapely and
        GeoPandas data (the ``geo`` extra); a list or object array of geometries too.
    scheme : str or Scheme or NonlinearScheme, default "lian4"
        A name from ``schemes()`` or a scheme object.
    levels : int, optional
        Levels of subdivision, as for ``subdivide``.
    options : Options, optional
        Settings to start from; keywords in ``settings`` change them.
    progress : callable, optional
        ``progress(done, total)``, called as the work goes (documents and GeoJSON).
    **settings
        The settings of ``subdivide``, and ``topology``, ``snap`` and ``on_invalid`` (default
        ``"reduce"``: a curve that smoothing would make invalid is refined less).

    Returns
    -------
    object
        The same kind of data: the document itself, new GeoJSON, new geometries.

    Raises
    ------
    InputError
        Naming the feature, ring or geometry at fault; ``MissingDependencyError`` for Shapely data
        without the extra.

    Examples
    --------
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
