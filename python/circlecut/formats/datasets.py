"""GIS datasets (optional extra ``circlecut[gis]``): GeoParquet through geopandas and pyarrow, and
GDAL's GeoPackage, Shapefile and FlatGeobuf through pyogrio. A dataset is read into a GeoDataFrame
and written from one, its attribute columns and its CRS kept; circlecut smooths its geometry column
(``integrations.shapely``), shared borders and validity as for any map.

>>> from circlecut.formats import datasets
>>> datasets.kind("roads.gpkg"), datasets.kind("parcels.parquet"), datasets.kind("notes.json")
('GPKG', 'parquet', None)
"""

from __future__ import annotations

import contextlib
import os
import warnings
from typing import Any

from ..errors import FormatError, MissingDependencyError
from .files import replaceable, staging_folder

#: Extension → how it is read and written: ``parquet`` (GeoParquet), or the GDAL driver's name.
KINDS: dict[str, str] = {
    ".parquet": "parquet",
    ".geoparquet": "parquet",
    ".gpkg": "GPKG",
    ".shp": "ESRI Shapefile",
    ".fgb": "FlatGeobuf",
}

#: Read and written as datasets when the other side of a conversion is one (GeoJSON into GeoParquet,
#: say); on their own, circlecut's own reader keeps everything of the file.
ALSO: dict[str, str] = {".geojson": "GeoJSON"}

#: The files a Shapefile is made of, besides the ``.shp``.
_SHAPEFILE_PARTS = (".shx", ".dbf", ".prj", ".cpg", ".qix", ".sbn", ".sbx")


def kind(path: str | None, also: bool = False) -> str | None:
    """How the dataset at ``path`` is read (``parquet`` or a GDAL driver), None if it is no dataset;
    with ``also``, GeoJSON counts too (``ALSO``)."""
    if not path or path == "-":
        return None
    extension = os.path.splitext(str(path))[1].lower()
    return KINDS.get(extension) or (ALSO.get(extension) if also else None)


def _geopandas() -> Any:
    try:
        import geopandas
    except ImportError:
        raise MissingDependencyError(
            "GIS datasets need the optional extra: pip install 'circlecut[gis]' (geopandas, pyarrow, pyogrio)"
        ) from None
    return geopandas


def read(path: str) -> Any:
    """The dataset at ``path`` as a GeoDataFrame (its first layer, for a GeoPackage of several)."""
    geopandas = _geopandas()
    what = kind(path, also=True)
    if what is None:
        raise FormatError(f"not a dataset circlecut reads (use {', '.join({**KINDS, **ALSO})})", source=path)
    if not os.path.exists(path):
        raise FormatError("no such file", source=path)
    if what == "ESRI Shapefile":
        _check_shapefile(path)
    try:
        if what == "parquet":
            frame = geopandas.read_parquet(path)
        else:
            frame = geopandas.read_file(path, engine="pyogrio")
    except ImportError as exc:
        raise MissingDependencyError(f"{path}: {exc}; pip install 'circlecut[gis]'") from None
    except MemoryError:
        raise
    except Exception as exc:  # the readers raise their own kinds (ArrowInvalid, DataSourceError, ...)
        raise FormatError(f"cannot read it as {what}: {_first_line(exc)}", source=path) from None
    prj = os.path.splitext(path)[0] + ".prj"
    if what == "ESRI Shapefile" and frame.crs is None and os.path.exists(prj) and os.path.getsize(prj):
        raise FormatError(
            "its .prj is not a coordinate system GDAL can read; fix it or remove it (the data would lose it)",
            source=path,
        )
    return frame


def _check_shapefile(path: str) -> None:
    """Refuses a ``.shp`` shorter or longer than its header says (cut off mid-record, the last shape
    would read as no geometry at all)."""
    with open(path, "rb") as handle:
        header = handle.read(100)
    if len(header) < 100:
        raise FormatError("not a Shapefile (shorter than its 100-byte header)", source=path)
    declared = 2 * int.from_bytes(header[24:28], "big")  # the file length, in 16-bit words
    actual = os.path.getsize(path)
    if declared != actual:
        raise FormatError(f"truncated or damaged: its header says {declared} bytes, the file has {actual}", source=path)


def write(frame: Any, path: str) -> None:
    """``frame`` (a GeoDataFrame) written to ``path`` in the format of its extension, atomically:
    into a staging folder beside it (``files.staging_folder``), then moved into place, so that a
    failed or stopped write leaves nothing behind and never half a dataset: a Shapefile's files
    replace the old ones all together, or not at all."""
    what = kind(path, also=True)
    if what is None:
        raise FormatError(f"not a dataset circlecut writes (use {', '.join({**KINDS, **ALSO})})", source=path)
    target, _ = replaceable(path)  # through a symbolic link; never over a FIFO or a device
    folder = os.path.dirname(target)
    stem, extension = os.path.splitext(os.path.basename(target))
    with staging_folder(folder) as work:
        staged = os.path.join(work, "dataset" + extension)
        try:
            if what == "parquet":
                frame.to_parquet(staged)
            elif what == "FlatGeobuf":
                # Without the spatial index, whose Hilbert order would reorder the rows.
                frame.to_file(staged, driver=what, engine="pyogrio", SPATIAL_INDEX="NO")
            else:
                if what == "ESRI Shapefile":
                    _warn_of_long_text(frame, path)
                frame.to_file(staged, driver=what, engine="pyogrio")
        except ImportError as exc:
            raise MissingDependencyError(f"{path}: {exc}; pip install 'circlecut[gis]'") from None
        except MemoryError:
            raise
        except Exception as exc:
            reason = _first_line(exc).replace(staged, path).replace(work, folder)
            raise FormatError(f"cannot write it as {what}: {reason}", source=path) from None
        if what != "ESRI Shapefile":
            os.replace(staged, target)
            return
        _swap_in(work, folder, stem)


def _warn_of_long_text(frame: Any, path: str) -> None:
    """A warning (one line on the command line) for each text column a Shapefile's .dbf cuts: it holds
    at most 254 bytes a value."""
    for column in frame.columns:
        if column == frame.geometry.name or frame[column].dtype.kind in "biufcmM":  # not text
            continue
        longest = max((len(v.encode("utf-8")) for v in frame[column] if isinstance(v, str)), default=0)
        if longest > 254:
            warnings.warn(
                f"{path}: column {column!r} has text of up to {longest} bytes, and a Shapefile keeps 254: "
                "it is cut (write .gpkg or .parquet to keep it whole)",
                stacklevel=2,
            )


def _swap_in(work: str, folder: str, stem: str) -> None:
    """A Shapefile's staged files (``dataset.*`` in ``work``) in place of ``stem.*`` in ``folder``:
    the old files are first moved aside (a part the new dataset lacks too, so that no stale ``.prj``
    describes it), then the new ones in, the ``.shp`` last; a failure puts everything back."""
    new = sorted(os.listdir(work), key=lambda name: name.endswith(".shp"))
    parts = {os.path.splitext(name)[1] for name in new} | set(_SHAPEFILE_PARTS)
    aside = os.path.join(work, "old")
    os.mkdir(aside)
    moved_aside: list[str] = []
    moved_in: list[str] = []
    try:
        for part in sorted(parts):
            if os.path.lexists(os.path.join(folder, stem + part)):
                os.replace(os.path.join(folder, stem + part), os.path.join(aside, stem + part))
                moved_aside.append(stem + part)
        for name in new:
            target = stem + os.path.splitext(name)[1]
            os.replace(os.path.join(work, name), os.path.join(folder, target))
            moved_in.append(target)
    except BaseException:
        for name in moved_in:
            with contextlib.suppress(OSError):
                os.remove(os.path.join(folder, name))
        for name in moved_aside:
            with contextlib.suppress(OSError):
                os.replace(os.path.join(aside, name), os.path.join(folder, name))
        raise


def replace_directory(staged: str, path: str) -> None:
    """The directory ``staged`` moved to ``path`` (a dataset written as parts, e.g. by Dask),
    replacing what was there only once the new one is complete."""
    if os.path.isdir(path):
        with staging_folder(os.path.dirname(os.path.abspath(path))) as old:
            os.replace(path, os.path.join(old, "dataset"))
            os.replace(staged, path)
    else:
        if os.path.exists(path):
            os.remove(path)
        os.replace(staged, path)


def _first_line(error: BaseException) -> str:
    text = str(error).strip().splitlines()
    return text[0] if text else type(error).__name__


__all__ = ["ALSO", "KINDS", "kind", "read", "replace_directory", "write"]
