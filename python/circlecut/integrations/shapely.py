"""Shapely 2 and GeoPandas (optional extra ``circlecut[geo]``).

``smooth(obj, scheme, levels, ...)`` takes a shapely geometry, an array or list of them, a GeoSeries or
a GeoDataFrame and returns the same kind: a GeoSeries keeps its index, name and CRS, a GeoDataFrame
its other columns. Lines (LineString, MultiLineString) are open curves, polygon rings (holes too)
closed ones, as in GeoJSON; points, empty and missing geometries pass through. The
geometries go to the native core as ragged arrays (``shapely.to_ragged_array``) in one batch call per
kind, not in a Python loop per geometry.

>>> import shapely
>>> from circlecut.integrations import shapely as cs
>>> square = shapely.Polygon([(0, 0), (2, 0), (2, 2), (0, 2)])
>>> round(cs.smooth(square, "lian4", 6).area, 5)  # 256 sides tangent to the unit circle
3.14175
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..api import smooth_collection
from ..errors import InputError, MissingDependencyError
from ..options import Options
from ..ragged import Ragged
from ..subdivision import resolve_scheme


def _shapely() -> Any:
    try:
        import shapely
    except ImportError:
        raise MissingDependencyError(
            "circlecut.integrations.shapely needs the optional extra: pip install 'circlecut[geo]' (shapely, geopandas)"
        ) from None
    return shapely


def is_geometry(obj: Any) -> bool:
    """Whether ``obj`` is something ``smooth`` takes: a shapely geometry, a GeoSeries or a
    GeoDataFrame (without importing shapely or geopandas when the caller has not)."""
    shapely, geopandas = sys.modules.get("shapely"), sys.modules.get("geopandas")
    return (shapely is not None and isinstance(obj, shapely.Geometry)) or (
        geopandas is not None and isinstance(obj, (geopandas.GeoSeries, geopandas.GeoDataFrame))
    )


def smooth(
    obj: Any, scheme: Any = "lian4", levels: int | None = None, *, options: Options | None = None, **settings: Any
) -> Any:
    """Shapely or GeoPandas data with every line and ring subdivided (the ``geo`` extra).

    Parameters
    ----------
    obj : shapely geometry or array_like of geometries or GeoSeries or GeoDataFrame
        Lines, rings, polygons with holes, their multi forms and collections; None and empty
        geometries pass through.
    scheme : str or Scheme or NonlinearScheme, default "lian4"
        A name from ``schemes()`` or a scheme object.
    levels : int, optional
        Levels of subdivision, as for ``subdivide``.
    options : Options, optional
        Settings to start from; keywords in ``settings`` change them.
    **settings
        The settings of ``circlecut.smooth``.

    Returns
    -------
    object
        New data of the same kind: a geometry, an object array, a GeoSeries or GeoDataFrame with
        its index, CRS and other columns.

    Raises
    ------
    InputError
        A bad geometry, named by its index (its label in a GeoSeries), or z coordinates.

    Examples
    --------
    >>> import shapely
    >>> from circlecut.integrations.shapely import smooth
    >>> round(smooth(shapely.Polygon([(0, 0), (4, 0), (0, 3)]), "lian4", levels=8).area, 4)  # pi r², r = 1
    3.1416
    """
    shapely = _shapely()
    chosen, opts = resolve_scheme(scheme, levels, options, settings)
    scheme_and_options = (chosen, opts)
    geopandas = sys.modules.get("geopandas")
    if geopandas is not None and isinstance(obj, geopandas.GeoDataFrame):
        out = obj.copy()
        column = obj.geometry.name
        out[column] = smooth(obj.geometry, chosen, options=opts)
        return out
    if geopandas is not None and isinstance(obj, geopandas.GeoSeries):
        values = _smooth_array(np.asarray(obj.array, dtype=object), scheme_and_options, labels=obj.index.tolist())
        return geopandas.GeoSeries(values, index=obj.index, crs=obj.crs, name=obj.name)
    if isinstance(obj, shapely.Geometry):
        return _smooth_array(np.array([obj], dtype=object), scheme_and_options)[0]
    try:
        array = np.asarray(obj, dtype=object)
    except (TypeError, ValueError):
        array = None
    if array is None or array.ndim != 1 or not all(g is None or isinstance(g, shapely.Geometry) for g in array):
        raise InputError(
            f"expected a shapely geometry, a 1-d array or list of them, a GeoSeries or a GeoDataFrame, "
            f"got {type(obj).__name__}"
        )
    return _smooth_array(array, scheme_and_options)


_LINES = ("LineString", "MultiLineString")
_POLYGONS = ("Polygon", "MultiPolygon")
#: Each shapely type id's name.
_KINDS = np.array(
    [
        "Point",
        "LineString",
        "LinearRing",
        "Polygon",
        "MultiPoint",
        "MultiLineString",
        "MultiPolygon",
        "GeometryCollection",
    ],
    dtype=object,
)


def _smooth_array(
    geoms: NDArray[Any], scheme_and_options: tuple[Any, Options], labels: Any = None, known: Any = None
) -> NDArray[Any]:
    """``geoms`` smoothed as one collection; ``known``: what the other parts of a map say of this
    part's vertices (``bordergraph.Known``)."""
    shapely = _shapely()
    out: NDArray[Any] = geoms.copy()
    kinds, live, label, present_families = _sorted(geoms, labels)
    rebuilt = _smooth_families(
        [(geoms[chosen], closed, _named(label, chosen)) for _, closed, chosen in present_families],
        scheme_and_options,
        known,
    )
    for (family, _, chosen), smoothed in zip(present_families, rebuilt):
        out[chosen] = smoothed
        singles = chosen[kinds[chosen] == family[0]]
        # to_ragged_array answers a mix of single and multi with multis
        if singles.size and shapely.get_type_id(out[singles[0]]) != shapely.get_type_id(geoms[singles[0]]):
            out[singles] = shapely.get_geometry(out[singles].astype(object), 0)
    for i in np.flatnonzero(live & (kinds == "GeometryCollection")):
        parts = shapely.get_parts(geoms[i])
        out[i] = shapely.geometrycollections(
            list(_smooth_array(parts, scheme_and_options, labels=[f"{label(i)} part {k}" for k in range(len(parts))]))
        )
    for i in np.flatnonzero(live & (kinds == "LinearRing")):
        ring = _smooth_families([(np.array([shapely.Polygon(geoms[i])]), True, _named(label, [i]))], scheme_and_options)
        out[i] = shapely.get_exterior_ring(ring[0][0])
    return out


def _sorted(geoms: NDArray[Any], labels: Any) -> tuple[NDArray[Any], NDArray[np.bool_], Any, list[Any]]:
    """Each geometry's kind, which are neither missing nor empty, how errors name them, and the lines
    and polygons among them (each family with its curves' closedness and the geometries' places);
    geometries with z coordinates are refused."""
    shapely = _shapely()
    present = ~shapely.is_missing(geoms.astype(object))
    kinds = np.full(len(geoms), "", dtype=object)
    kinds[present] = _KINDS[shapely.get_type_id(geoms[present].astype(object))]
    live = present.copy()
    live[present] = ~shapely.is_empty(geoms[present].astype(object))
    label = (lambda i: repr(labels[i])) if labels is not None else str
    with_z = np.flatnonzero(live)[shapely.has_z(geoms[live].astype(object))]
    if with_z.size:
        raise InputError(
            f"geometry {label(with_z[0])}: has z coordinates; circlecut smooths 2-D curves "
            "(drop them first, e.g. shapely.force_2d)"
        )
    families = [
        (family, closed, np.flatnonzero(live & np.isin(kinds, family)))
        for family, closed in ((_LINES, False), (_POLYGONS, True))
    ]
    present_families = [f for f in families if f[2].size]
    return kinds, live, label, present_families


def _graph_input(geoms: NDArray[Any], labels: Any = None) -> tuple[Any, NDArray[np.bool_]]:
    """The lines and rings of ``geoms`` as ``_smooth_array`` gives them to the border graph, and
    which are closed."""
    _, _, label, present_families = _sorted(geoms, labels)
    parts = [_Family(geoms[chosen], closed, _named(label, chosen)) for _, closed, chosen in present_families]
    return _joined(parts)


def _named(label: Any, chosen: Any) -> Any:
    """How errors name a family's geometry ``k``: as ``label`` names geometry ``chosen[k]``."""
    return lambda k: label(chosen[k])


def _joined(parts: list[_Family]) -> tuple[Any, NDArray[np.bool_]]:
    """The curves of every family as one collection, and which are closed."""
    curves = Ragged.joined([f.curves for f in parts])
    return curves, np.concatenate([np.full(len(f.curves), f.closed) for f in parts] or [np.zeros(0, dtype=bool)])


class _Family:
    """The curves of one family of geometries (lines, or polygons) as ragged arrays."""

    def __init__(self, geoms: NDArray[Any], closed: bool, name: Any):
        shapely = _shapely()
        self.closed = closed
        self.kind, coords, self.offsets = shapely.to_ragged_array(geoms)
        curve_offsets = np.asarray(self.offsets[0], dtype=np.int64)
        if closed:
            # Rings repeat their first position at the end: dropped here, restored in ``rebuilt``.
            keep = np.ones(len(coords), dtype=bool)
            keep[curve_offsets[1:] - 1] = False
            coords = coords[keep]
            curve_offsets = curve_offsets - np.arange(len(curve_offsets))
        self.curves = Ragged(coords, curve_offsets)
        self.owners = _owners(self.offsets)
        self.name = name

    def rebuilt(self, smoothed: Sequence[NDArray[np.float64]]) -> NDArray[Any]:
        shapely = _shapely()
        ragged = Ragged.of(smoothed)
        coords, new_offsets = ragged.coords, ragged.offsets
        lengths = ragged.lengths
        if self.closed and len(coords):
            # Each ring's first point again at its end, in one gather (np.insert, or a mask, costs as
            # much as the levels for many small rings): ring r's points move r places on.
            shifted = new_offsets + np.arange(len(new_offsets))
            source = np.arange(len(coords) + len(lengths)) - np.repeat(np.arange(len(lengths)), lengths + 1)
            source[shifted[1:] - 1] = new_offsets[:-1]
            coords, new_offsets = np.take(coords, source, axis=0), shifted
        parts = (new_offsets.astype(self.offsets[0].dtype), *self.offsets[1:])
        return np.asarray(shapely.from_ragged_array(self.kind, coords, parts), dtype=object)


def _smooth_families(
    families: list[tuple[NDArray[Any], bool, list[str]]], scheme_and_options: tuple[Any, Options], known: Any = None
) -> list[Any]:
    """Lines and polygons smoothed as one collection (so that they keep the borders they share), each
    family rebuilt with its parts' structure. The rings of one geometry make a group (they may not
    cross one another); the groups of lines and of polygons are apart."""
    chosen, opts = scheme_and_options
    parts = [_Family(geoms, closed, name) for geoms, closed, name in families]
    curves, closed = _joined(parts)
    groups = np.concatenate([f.owners + k * (1 << 40) for k, f in enumerate(parts)])
    labels = _CurveNames(parts)
    smoothed = smooth_collection(chosen, curves, closed, opts, labels=labels, groups=groups, shared=True, known=known)
    out, start = [], 0
    for f in parts:
        out.append(f.rebuilt(smoothed[start : start + len(f.curves)]))
        start += len(f.curves)
    return out


class _CurveNames(Sequence[str]):
    """Each curve's name in errors and reports (``geometry 'a'``), made when asked for: its
    geometry's, as its family names it."""

    def __init__(self, parts: list[_Family]):
        self._parts = parts
        self._starts = np.cumsum([0] + [len(f.curves) for f in parts])

    def __len__(self) -> int:
        return int(self._starts[-1])

    def __getitem__(self, k: int) -> str:  # type: ignore[override]
        k = range(len(self))[k]
        p = int(np.searchsorted(self._starts, k, side="right")) - 1
        family = self._parts[p]
        return f"geometry {family.name(int(family.owners[k - self._starts[p]]))}"


def _owners(offsets: tuple[Any, ...]) -> NDArray[np.int64]:
    """The geometry each curve of a ragged array belongs to."""
    owner = np.arange(len(offsets[0]) - 1)
    for level in offsets[1:]:  # curves → parts → geometries
        owner = np.searchsorted(np.asarray(level), owner, side="right") - 1
    return owner.astype(np.int64)
