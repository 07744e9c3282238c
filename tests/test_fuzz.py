"""Fuzzing the Python API and every reader with generated documents, valid and broken: each is read
and smoothed, and what must hold for all of them is a typed error (``circlecut.InputError``) or
finite curves, the caller's data unchanged, and one thread giving what two give.

``make test`` runs ``CIRCLECUT_FUZZ_EXAMPLES`` examples per test (100 by default); ``make fuzz`` many
more. Every input that ever failed is kept in ``tests/corpus/`` and replayed by
``test_the_corpus_of_past_failures``."""

import contextlib
import copy
import functools
import json
import os
import tempfile
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import circlecut
from circlecut import formats
from support import SCHEMES

#: A numpy warning would reach a user's terminal: here it is a failure.
pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")
EXAMPLES = int(os.environ.get("CIRCLECUT_FUZZ_EXAMPLES", "100"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow])
CORPUS = Path(__file__).parent / "corpus"

# -- pieces of documents -------------------------------------------------------------------------

numbers = st.one_of(
    st.integers(-5, 5),
    st.floats(-100, 100),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 5e-324, 1e-310, 1e300, -1e308, 1.7976931348623157e308, 10**400]),
)
junk = st.one_of(st.none(), st.booleans(), st.text(max_size=4), st.just({}), st.just([]))
coordinate = st.one_of(numbers, numbers, numbers, junk)
position = st.one_of(st.lists(coordinate, min_size=2, max_size=2), st.lists(coordinate, max_size=4), junk)
positions = st.lists(position, max_size=9)
rings = st.lists(positions, max_size=3)


def _json(value) -> str:
    try:
        return json.dumps(value)
    except (ValueError, OverflowError):  # a huge integer's float
        return json.dumps(value, default=str)


@st.composite
def geometries(draw, depth: int = 2):
    kind = draw(
        st.sampled_from(
            [
                "Point",
                "LineString",
                "Polygon",
                "MultiPoint",
                "MultiLineString",
                "MultiPolygon",
                "GeometryCollection",
                "?",
            ]
        )
    )
    if kind == "GeometryCollection":
        children = draw(st.lists(geometries(depth - 1), max_size=3)) if depth > 0 else []
        return {"type": kind, "geometries": children}
    coordinates = {
        "Point": position,
        "MultiPoint": positions,
        "LineString": positions,
        "MultiLineString": rings,
        "Polygon": rings,
        "MultiPolygon": st.lists(rings, max_size=3),
        "?": st.one_of(junk, positions),
    }[kind]
    return {"type": draw(st.one_of(st.just(kind), st.just(kind), junk)), "coordinates": draw(coordinates)}


@st.composite
def geojson_documents(draw):
    features = draw(
        st.lists(
            st.fixed_dictionaries(
                {"type": st.just("Feature"), "geometry": st.one_of(geometries(), st.none()), "properties": st.just({})}
            ),
            max_size=4,
        )
    )
    return draw(st.sampled_from([{"type": "FeatureCollection", "features": features}, *features[:1]]) | geometries())


@st.composite
def topojson_documents(draw):
    arcs = draw(
        st.lists(st.lists(st.lists(st.one_of(st.integers(-50, 50), coordinate), max_size=3), max_size=6), max_size=5)
    )
    arc_refs = st.lists(st.integers(-7, 7), max_size=4)
    geometry = st.one_of(
        st.fixed_dictionaries({"type": st.just("LineString"), "arcs": arc_refs}),
        st.fixed_dictionaries({"type": st.just("Polygon"), "arcs": st.lists(arc_refs, max_size=3)}),
        st.fixed_dictionaries(
            {"type": st.just("MultiPolygon"), "arcs": st.lists(st.lists(arc_refs, max_size=2), max_size=2)}
        ),
        st.fixed_dictionaries({"type": junk, "arcs": junk}),
    )
    document = {"type": "Topology", "objects": {"a": draw(geometry), "b": draw(geometry)}, "arcs": arcs}
    if draw(st.booleans()):
        document["transform"] = {
            "scale": draw(st.lists(coordinate, max_size=3)),
            "translate": draw(st.lists(coordinate, max_size=3)),
        }
    return document


svg_number = st.one_of(
    st.integers(-20, 20).map(str),
    st.floats(-50, 50).map(lambda x: f"{x:.3g}"),
    st.sampled_from(["e", "1e", "-", ".", "1e999", "nan", "1.5.5", ""]),
)


@st.composite
def svg_documents(draw):
    def numbers_text(low: int, high: int) -> str:
        sep = draw(st.sampled_from([" ", ",", ", ", "\n"]))
        return sep.join(draw(st.lists(svg_number, min_size=low, max_size=high)))

    def path_data() -> str:
        parts = []
        for _ in range(draw(st.integers(0, 6))):
            parts.append(draw(st.sampled_from(list("MmLlHhVvCcSsQqTtAaZz") + ["X"])) + " " + numbers_text(0, 7))
        return " ".join(parts)

    transform = st.one_of(
        st.just(""),
        st.builds(
            lambda n, a: f"{n}({a})",
            st.sampled_from(["matrix", "translate", "scale", "rotate", "skewX", "skewY", "bogus"]),
            st.just(""),
        ),
    )
    shapes = []
    for _ in range(draw(st.integers(0, 4))):
        tag = draw(st.sampled_from(["polygon", "polyline", "path", "rect", "circle", "line", "g"]))
        attributes = {
            "polygon": lambda: f'points="{numbers_text(0, 8)}"',
            "polyline": lambda: f'points="{numbers_text(0, 8)}"',
            "path": lambda: f'd="{path_data()}"',
            "rect": lambda: " ".join(f'{a}="{draw(svg_number)}"' for a in ("x", "y", "width", "height", "rx")),
            "circle": lambda: f'r="{draw(svg_number)}"',
            "line": lambda: f'x2="{draw(svg_number)}"',
            "g": lambda: "",
        }[tag]()
        kind = draw(transform)
        if kind:
            kind = kind.replace("()", f"({numbers_text(0, 7)})")
            attributes += f' transform="{kind}"'
        if draw(st.booleans()):
            attributes += ' fill="none" stroke="black"'
        shapes.append(f"<{tag} {attributes}/>")
    body = "".join(shapes)
    return f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {draw(svg_number)} 10">{body}</svg>'


csv_line = st.one_of(
    st.builds(lambda x, y: f"{x},{y}", svg_number, svg_number),
    st.sampled_from(["", "x,y", "# comment", "1,2,3", ",", "NaN,1", "inf,0", "1;2", "curve,x,y"]),
)

# -- what every document must satisfy ------------------------------------------------------------


def _points_of(document) -> list[np.ndarray]:
    return [np.asarray(c.points, dtype=float).reshape(-1, 2) for c in document.curves]


def _smoothed(text: str, fmt: str, threads: int, **settings_):
    document = formats.read(text, fmt)
    circlecut.smooth(document, settings_.pop("scheme", "lian4"), threads=threads, **settings_)
    return document


def check_document(text: str, fmt: str, **settings_) -> None:
    """Read, smoothed with one thread and with two: a typed error, or finite curves and equal output."""
    try:
        one = _smoothed(text, fmt, 1, **settings_)
    except circlecut.InputError:
        return
    for points in _points_of(one):
        assert np.isfinite(points).all(), points
    two = _smoothed(text, fmt, 2, **settings_)
    for a, b in zip(_points_of(one), _points_of(two), strict=True):
        np.testing.assert_array_equal(a, b)
    try:
        written = formats.convert(one, fmt)
    except circlecut.InputError:
        return
    if fmt != "dxf":  # a DXF file holds the time it was written
        assert written == formats.convert(two, fmt)


SETTINGS = st.one_of(
    st.fixed_dictionaries({"scheme": st.sampled_from(SCHEMES), "levels": st.integers(0, 3)}),
    st.fixed_dictionaries({"scheme": st.sampled_from(["lian4", "chaikin"]), "tolerance": st.sampled_from([0.5, 0.05])}),
    st.fixed_dictionaries(
        {"scheme": st.just("lian4"), "levels": st.just(2), "keep_corners": st.sampled_from([30, 90])}
    ),
)


@FUZZ
@given(
    st.one_of(
        positions,
        st.lists(st.fixed_dictionaries({"points": positions, "closed": st.one_of(st.booleans(), junk)}), max_size=3),
        junk,
    ),
    SETTINGS,
)
def test_json_curves(value, settings_):
    check_document(_json(value), "json", **settings_)


@FUZZ
@given(st.lists(csv_line, max_size=12), SETTINGS)
def test_csv(lines, settings_):
    check_document("\n".join(lines), "csv", **settings_)


@FUZZ
@given(geojson_documents(), SETTINGS)
def test_geojson(document, settings_):
    check_document(_json(document), "geojson", **settings_)


@FUZZ
@given(topojson_documents(), SETTINGS)
def test_topojson(document, settings_):
    check_document(_json(document), "topojson", **settings_)


@FUZZ
@given(svg_documents(), SETTINGS)
def test_svg(text, settings_):
    check_document(text, "svg", **settings_)


@FUZZ
@given(st.lists(st.tuples(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6)), max_size=8), st.booleans(), st.integers(0, 400))
def test_dxf(points, closed, cut):
    ezdxf = pytest.importorskip("ezdxf")
    import io

    drawing = ezdxf.new()
    if points:
        drawing.modelspace().add_lwpolyline(points, close=closed)
    stream = io.StringIO()
    drawing.write(stream)
    text = stream.getvalue()
    check_document(text, "dxf", levels=2)
    check_document(text[: len(text) * cut // 400], "dxf", levels=1)  # cut anywhere


#: One small dataset in each GIS format circlecut reads, written once per test process.
DATASET_KINDS = (".parquet", ".gpkg", ".fgb", ".shp", ".geojson")


@functools.cache
def _dataset_bytes(extension: str) -> dict[str, bytes]:
    """Every file of a small dataset (three polygons with an attribute) as the format writes it."""
    geopandas = pytest.importorskip("geopandas")
    shapely = pytest.importorskip("shapely")
    from circlecut.formats import datasets

    frame = geopandas.GeoDataFrame(
        {"name": ["a", "b", "c"]},
        geometry=[
            shapely.Polygon([(0, 0), (4, 0), (4, 3)]),
            shapely.Polygon([(5, 0), (6, 1), (7, 0)]),
            shapely.Polygon([(10, 10), (14, 10), (14, 13), (10, 13)]),
        ],
        crs="EPSG:4326",
    )
    with tempfile.TemporaryDirectory() as folder:
        datasets.write(frame, str(Path(folder) / f"source{extension}"))
        return {p.suffix: p.read_bytes() for p in Path(folder).iterdir() if p.stem == "source"}


@pytest.mark.gis
@FUZZ
@given(
    st.sampled_from(DATASET_KINDS),
    st.one_of(st.none(), st.floats(0, 1)),
    st.lists(st.tuples(st.floats(0, 1, exclude_max=True), st.integers(0, 255)), max_size=8),
    SETTINGS,
)
def test_damaged_datasets(tmp_path_factory, extension, cut, flips, settings_):
    """A dataset cut short or with bytes changed, in each format: read and smoothed it gives a typed
    error or a dataset that is written back; nothing else."""
    from circlecut.formats import datasets
    from circlecut.integrations.shapely import smooth

    files = _dataset_bytes(extension)
    folder = tmp_path_factory.mktemp("damaged")
    main = bytearray(files[extension])
    if cut is not None:
        main = main[: int(cut * len(main))]
    for where, value in flips:
        if main:
            main[int(where * len(main))] = value
    for suffix, data in files.items():
        (folder / f"in{suffix}").write_bytes(bytes(main) if suffix == extension else data)
    with contextlib.suppress(circlecut.InputError), warnings.catch_warnings():
        warnings.simplefilter("ignore")  # GDAL and pyogrio warn of what they skip; the result is checked
        frame = datasets.read(str(folder / f"in{extension}"))
        smoothed = smooth(frame, **settings_)
        datasets.write(smoothed, str(folder / "out.parquet"))
        assert len(datasets.read(str(folder / "out.parquet"))) == len(frame)


@FUZZ
@given(geojson_documents(), st.sampled_from(SCHEMES))
def test_the_caller_s_objects_are_left_unchanged(document, name):
    before = copy.deepcopy(document)
    with contextlib.suppress(circlecut.InputError):
        circlecut.smooth(document, name, 2)
    assert _json(document) == _json(before)


@FUZZ
@given(
    st.lists(st.tuples(numbers, numbers), max_size=8),
    st.sampled_from(SCHEMES),
    st.integers(0, 4),
    st.booleans(),
    st.one_of(st.none(), st.floats(1e-6, 10)),
)
def test_arrays_in_are_left_unchanged_and_give_finite_points_or_an_error(cells, name, levels, closed, tolerance):
    try:
        points = np.array(cells, dtype=float).reshape(-1, 2)
    except OverflowError:
        return
    before = points.copy()
    try:
        if tolerance is None:
            out = circlecut.subdivide(points, name, levels, closed=closed)
        else:
            out = circlecut.subdivide(points, name, closed=closed, tolerance=tolerance)
    except circlecut.InputError:
        out = None
    np.testing.assert_array_equal(points, before)
    if out is not None:
        assert np.isfinite(out).all()
        if tolerance is None:
            np.testing.assert_array_equal(out, circlecut.subdivide(points, name, levels, closed=closed, threads=2))


def _corpus():
    return sorted(p for p in CORPUS.iterdir() if p.name != "README.md") if CORPUS.is_dir() else []


@pytest.mark.parametrize("path", _corpus(), ids=lambda p: p.name)
def test_the_corpus_of_past_failures(path):
    text = path.read_text()
    fmt = formats.format_of(str(path), None)
    for settings_ in ({"levels": 3}, {"tolerance": 0.05}, {"levels": 2, "scheme": "lian4", "eps": 0.0}):
        check_document(text, fmt, **settings_)
