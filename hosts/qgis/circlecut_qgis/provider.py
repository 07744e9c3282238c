"""The Processing provider ``circlecut`` and its algorithms ``circlecut:smooth`` and ``circlecut:arcs``.

Every layer's features go to circlecut as one GeoJSON collection, so that borders the polygons share
are smoothed once and stay shared (``topology``), and polygons stay valid; attributes, the CRS and
the geometry type are kept."""

import json

from qgis.core import (
    QgsFeature,
    QgsFeatureSink,
    QgsGeometry,
    QgsProcessing,
    QgsProcessingAlgorithm,
    QgsProcessingException,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterNumber,
    QgsProcessingProvider,
    QgsWkbTypes,
)

try:
    import circlecut
    import circlecut.arcs
    from circlecut import formats
except ImportError:  # said in the algorithm's error, where a user sees it
    circlecut = None

NAMES = [s["name"] for s in circlecut.schemes()] if circlecut else ["lian4"]
DEFAULT = NAMES.index("lian4") if "lian4" in NAMES else 0
# Every scheme parameter of the registry, once (w is dlg4's, lian3's and lian3b's): an optional
# setting each, passed to the chosen scheme when it takes it.
PARAMS = {}
for _info in circlecut.schemes() if circlecut else []:
    for _param in _info["params"]:
        PARAMS.setdefault(_param["name"], {**_param, "schemes": []})["schemes"].append(_info["name"])


def _require():
    if circlecut is None:
        raise QgsProcessingException(
            "the circlecut package is missing: reinstall the plugin from its zip (it carries the package), "
            "or install circlecut for QGIS's Python"
        )


class _Base(QgsProcessingAlgorithm):
    INPUT, SCHEME, LEVELS, TOLERANCE, KEEP_CORNERS, TOPOLOGY, OUTPUT = (
        "INPUT",
        "SCHEME",
        "LEVELS",
        "TOLERANCE",
        "KEEP_CORNERS",
        "TOPOLOGY",
        "OUTPUT",
    )

    def group(self):
        return "Smoothing"

    def groupId(self):
        return "smoothing"

    def createInstance(self):
        return type(self)()

    def add_common(self, levels=True):
        self.addParameter(
            QgsProcessingParameterFeatureSource(
                self.INPUT, "Input layer", [QgsProcessing.TypeVectorLine, QgsProcessing.TypeVectorPolygon]
            )
        )
        self.addParameter(QgsProcessingParameterEnum(self.SCHEME, "Scheme", options=NAMES, defaultValue=DEFAULT))
        if levels:
            self.addParameter(
                QgsProcessingParameterNumber(
                    self.LEVELS, "Levels", QgsProcessingParameterNumber.Integer, 3, False, 0, 12
                )
            )
        self.addParameter(
            QgsProcessingParameterNumber(
                self.TOLERANCE,
                "Tolerance to the limit curve (0: by levels)" if levels else "Tolerance to the limit curve",
                QgsProcessingParameterNumber.Double,
                0.0 if levels else 0.001,
                False,
                0.0,
            )
        )
        self.addParameter(
            QgsProcessingParameterNumber(
                self.KEEP_CORNERS,
                "Keep corners of at least (degrees, 0: none)",
                QgsProcessingParameterNumber.Double,
                0.0,
                False,
                0.0,
                180.0,
            )
        )
        self.addParameter(QgsProcessingParameterBoolean(self.TOPOLOGY, "Keep shared borders shared", True))
        for name, param in PARAMS.items():
            number = QgsProcessingParameterNumber
            kind = number.Integer if param["range"]["integer"] else number.Double
            label = f"{name} ({', '.join(param['schemes'])}; default {param['default']:g}): {param['doc']}"
            self.addParameter(number(f"PARAM_{name.upper()}", label, kind, None, True))

    def settings(self, parameters, context, levels=True):
        chosen = {"topology": self.parameterAsBool(parameters, self.TOPOLOGY, context)}
        tolerance = self.parameterAsDouble(parameters, self.TOLERANCE, context)
        if tolerance > 0:
            chosen["tolerance"] = tolerance
        elif levels:
            chosen["levels"] = self.parameterAsInt(parameters, self.LEVELS, context)
        corners = self.parameterAsDouble(parameters, self.KEEP_CORNERS, context)
        if corners > 0:
            chosen["keep_corners"] = corners
        scheme = NAMES[self.parameterAsEnum(parameters, self.SCHEME, context)]
        for name, param in PARAMS.items():
            key = f"PARAM_{name.upper()}"
            if scheme in param["schemes"] and parameters.get(key) is not None:
                chosen[name] = self.parameterAsDouble(parameters, key, context)
        return scheme, chosen

    def collection(self, source):
        features = list(source.getFeatures())

        def geometry(feature):
            return _geojson(feature.geometry()) if feature.hasGeometry() else None

        data = {
            "type": "FeatureCollection",
            "features": [{"type": "Feature", "properties": {}, "geometry": geometry(f)} for f in features],
        }
        return features, data


def _geojson(geometry):
    """A QGIS geometry as GeoJSON, its coordinates exactly (``asJson`` rounds some in their last
    digits, and the library's result would then differ from what it makes of the layer's file)."""

    def xy(points):
        return [[p.x(), p.y()] for p in points]

    if not QgsWkbTypes.isCurvedType(geometry.wkbType()):
        multi = geometry.isMultipart()
        if geometry.type() == QgsWkbTypes.PolygonGeometry:
            if multi:
                return {"type": "MultiPolygon", "coordinates": [[xy(r) for r in p] for p in geometry.asMultiPolygon()]}
            return {"type": "Polygon", "coordinates": [xy(r) for r in geometry.asPolygon()]}
        if geometry.type() == QgsWkbTypes.LineGeometry:
            if multi:
                return {"type": "MultiLineString", "coordinates": [xy(line) for line in geometry.asMultiPolyline()]}
            return {"type": "LineString", "coordinates": xy(geometry.asPolyline())}
    return json.loads(geometry.asJson(17))


class SmoothAlgorithm(_Base):
    def name(self):
        return "smooth"

    def displayName(self):
        return "Smooth (circlecut)"

    def shortHelpString(self):
        return (
            "Smooths lines and polygons by subdivision: lian4 (a tangential polygon becomes its incircle), Chaikin "
            "and the other schemes of circlecut, by levels or within a tolerance of the limit curve. Borders that "
            "polygons share stay shared; polygons stay valid; attributes and the CRS are kept."
        )

    def initAlgorithm(self, config=None):
        self.add_common()
        self.addParameter(QgsProcessingParameterFeatureSink(self.OUTPUT, "Smoothed"))

    def processAlgorithm(self, parameters, context, feedback):
        _require()
        source = self.parameterAsSource(parameters, self.INPUT, context)
        scheme, chosen = self.settings(parameters, context)
        features, data = self.collection(source)
        try:
            smoothed = circlecut.smooth(data, scheme, **chosen)
        except circlecut.InputError as error:
            raise QgsProcessingException(str(error)) from None
        sink, dest = self.parameterAsSink(
            parameters, self.OUTPUT, context, source.fields(), source.wkbType(), source.sourceCrs()
        )
        for feature, new in zip(features, smoothed["features"]):
            out = QgsFeature(feature)
            if new["geometry"] is not None:
                geometry = QgsGeometry.fromWkt(_wkt(new["geometry"]))
                if QgsWkbTypes.isMultiType(source.wkbType()):
                    geometry.convertToMultiType()
                out.setGeometry(geometry)
            sink.addFeature(out, QgsFeatureSink.FastInsert)
            if feedback.isCanceled():
                break
        return {self.OUTPUT: dest}


def _ring(points):
    return "(" + ", ".join(f"{x!r} {y!r}" for x, y, *_ in points) + ")"


def _wkt(geometry):
    """GeoJSON lines and polygons as WKT, every coordinate exactly."""
    kind, c = geometry["type"], geometry["coordinates"]
    if kind == "LineString":
        return f"LINESTRING{_ring(c)}"
    if kind == "MultiLineString":
        return "MULTILINESTRING(" + ", ".join(_ring(line) for line in c) + ")"
    if kind == "Polygon":
        return "POLYGON(" + ", ".join(_ring(r) for r in c) + ")"
    if kind == "MultiPolygon":
        return "MULTIPOLYGON(" + ", ".join("(" + ", ".join(_ring(r) for r in p) + ")" for p in c) + ")"
    raise QgsProcessingException(f"circlecut smooths lines and polygons, not {kind}")


class ArcsAlgorithm(_Base):
    def name(self):
        return "arcs"

    def displayName(self):
        return "Smooth into arcs (circlecut)"

    def shortHelpString(self):
        return (
            "The limit curve of every line and ring as circular arcs and segments within the tolerance: curved "
            "geometries (CircularString, CompoundCurve, CurvePolygon), for CAD and CAM."
        )

    def initAlgorithm(self, config=None):
        self.add_common(levels=False)
        self.addParameter(QgsProcessingParameterFeatureSink(self.OUTPUT, "Arcs"))

    def processAlgorithm(self, parameters, context, feedback):
        _require()
        source = self.parameterAsSource(parameters, self.INPUT, context)
        scheme, chosen = self.settings(parameters, context, levels=False)
        if "tolerance" not in chosen:
            raise QgsProcessingException("arcs need a tolerance: the distance they may keep from the limit curve")
        features, data = self.collection(source)
        # The library's own path, as `circlecut smooth map.geojson -o map.wkt --arcs` takes it: shared
        # borders fitted once and held valid, one WKT geometry per feature with its holes.
        settings = {k: chosen.pop(k) for k in list(chosen) if k in PARAMS}
        document = formats.read(json.dumps(data), "geojson")
        try:
            circlecut.arcs.limit_document(circlecut.scheme(scheme, **settings), document, circlecut.Options(**chosen))
            lines = formats.convert(document, "wkt").splitlines()
        except circlecut.InputError as error:
            raise QgsProcessingException(str(error)) from None
        curved = QgsWkbTypes.curveType(QgsWkbTypes.flatType(source.wkbType()))
        multi = QgsWkbTypes.isMultiType(source.wkbType())
        if multi:
            curved = QgsWkbTypes.multiType(curved)
        sink, dest = self.parameterAsSink(parameters, self.OUTPUT, context, source.fields(), curved, source.sourceCrs())
        for feature, text in zip(features, lines):
            out = QgsFeature(feature)
            if feature.hasGeometry():
                geometry = QgsGeometry.fromWkt(text)
                if multi:
                    geometry.convertToMultiType()
                out.setGeometry(geometry)
            sink.addFeature(out, QgsFeatureSink.FastInsert)
            if feedback.isCanceled():
                break
        return {self.OUTPUT: dest}


class CirclecutProvider(QgsProcessingProvider):
    def id(self):
        return "circlecut"

    def name(self):
        return "circlecut"

    def longName(self):
        return f"circlecut {circlecut.__version__ if circlecut else ''}".strip()

    def loadAlgorithms(self):
        self.addAlgorithm(SmoothAlgorithm())
        self.addAlgorithm(ArcsAlgorithm())
