"""The ``circlecut`` command: ``schemes``, ``smooth``, ``info``, ``demo``, ``gallery``, ``findings``.

Every error reaches the user as one line on stderr: bad input (a file, an option, a value) exits 2,
an internal error exits 1 and asks for a report, Ctrl-C exits 130; no traceback is printed.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import re
import shutil
import signal
import sys
import textwrap
import threading
import time
import warnings
from collections.abc import Iterator, Sequence
from typing import Any, NoReturn, TextIO

from . import _native
from ._checks import as_levels
from ._native import __version__
from .api import smooth_curves
from .arcs import limit_document
from .errors import FormatError, InputError, InternalError, MissingDependencyError, TooManyPointsError, in_source
from .formats import (
    FORMATS,
    ReadSettings,
    WriteSettings,
    convert_chunks,
    datasets,
    detect,
    format_of,
    read,
    require_arcs,
)
from .formats.files import read_text, write_atomic
from .formats.gcode import Machine
from .options import DEFAULT_MAX_POINTS, Options
from .pipeline import Report
from .subdivision import registry
from .subdivision import scheme as make_scheme

EXAMPLES = """examples:
  circlecut smooth square.json -o round.json --scheme lian4 --levels 6
  circlecut smooth - --levels 4 < polygon.json > smooth.json
  circlecut smooth lines.csv -o lines.json --open --scheme chaikin --levels 3
  circlecut smooth countries.geojson -o smooth.geojson --tolerance 0.001 --keep-corners 100
  circlecut smooth drawing.svg -o smooth.svg --levels 5 --keep-corners 60
  circlecut smooth outline.json -o outline.dxf --max-segment 0.5
  circlecut smooth outline.json -o outline.gcode --arcs --tolerance 0.01 --feed 800
  circlecut info countries.geojson --scheme lian4 --levels 8
"""


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line on stderr, exit status 2; ``-1e-3`` is a number, not an option."""

    def __init__(self, *args: Any, **kwargs: Any):
        super().__init__(*args, **kwargs)
        # argparse's own pattern knows -1 and -0.5 but not -1e-3 (a depth below the work, say).
        self._negative_number_matcher = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")

    def error(self, message: str) -> NoReturn:
        sys.stderr.write(f"{self.prog}: error: {_printable(message)} (see {self.prog} --help)\n")
        sys.exit(2)


def _indices(text: str) -> list[int]:
    try:
        return [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected vertex indices like 0,4,9, got {text!r}") from None


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="circlecut",
        description="Curves by subdivision: circles from polygons.",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"circlecut {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    schemes = sub.add_parser("schemes", help="list the schemes, their parameters and caveats")
    schemes.add_argument("--json", action="store_true", help="the registry as JSON, for programs")
    extensions = ", ".join(e for f in FORMATS.values() for e in f.extensions)
    formats = tuple(FORMATS)

    smooth = sub.add_parser(
        "smooth",
        help="subdivide the curves of a file or of stdin",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    smooth.add_argument("input", help=f"input file ({extensions}), or - for stdin; e.g. shapes.geojson")
    smooth.add_argument(
        "-o", "--output", help="output file, written atomically, or - for stdout (the default); e.g. -o smooth.svg"
    )
    smooth.add_argument(
        "--scheme",
        help="scheme name (default: a design file's, else lian4; see 'circlecut schemes'); e.g. --scheme chaikin",
    )
    _scheme_options(smooth)
    smooth.add_argument(
        "--levels", type=int, help="levels of subdivision (default: a design file's, else 1); e.g. --levels 6"
    )
    smooth.add_argument(
        "--tolerance",
        type=float,
        help="instead of --levels: within this distance of the scheme's limit curve, with the points that takes "
        "(each input edge refined only as deep as it needs); e.g. --tolerance 0.01",
    )
    smooth.add_argument(
        "--max-segment",
        type=float,
        help="instead of --levels: level until no edge is longer than this; e.g. --max-segment 0.5",
    )
    smooth.add_argument(
        "--keep-corners",
        type=float,
        metavar="DEGREES",
        help="keep vertices turning by at least this angle sharp; e.g. --keep-corners 60",
    )
    smooth.add_argument(
        "--corners",
        type=_indices,
        metavar="I,J,...",
        help="keep these vertices of every curve sharp; e.g. --corners 0,4",
    )
    smooth.add_argument(
        "--open", action="store_true", help='JSON/CSV curves without a "closed" member are open; e.g. --open'
    )
    smooth.add_argument(
        "--no-keep-ends",
        dest="keep_ends",
        action="store_false",
        help="let open curves' ends move (default: they stay fixed); e.g. --no-keep-ends",
    )
    smooth.add_argument(
        "--no-topology",
        dest="topology",
        action="store_false",
        help="GeoJSON and TopoJSON: smooth each ring and line alone (default: borders that rings share stay "
        "shared); e.g. --no-topology",
    )
    smooth.add_argument(
        "--snap",
        type=float,
        metavar="DISTANCE",
        help="vertices this close count as shared (rounded to a grid of this size; default: only equal "
        "vertices); e.g. --snap 1e-6",
    )
    smooth.add_argument(
        "--on-invalid",
        choices=("reduce", "raise", "keep"),
        default="reduce",
        help="where smoothing would make a valid geometry invalid: refine those curves less (reduce, the "
        "default), fail naming the curve (raise), or keep what the scheme gives; e.g. --on-invalid raise",
    )
    smooth.add_argument(
        "--precision",
        type=int,
        metavar="DIGITS",
        help="round the output's coordinates to this many decimal places (smaller text files); e.g. --precision 6",
    )
    smooth.add_argument(
        "--flatten-tolerance",
        type=float,
        help="SVG: flatten curved path segments to within this distance in drawing units (default: 1/1000 "
        "of the drawing's diagonal); e.g. --flatten-tolerance 0.1",
    )
    smooth.add_argument(
        "--svg-endpoints",
        dest="svg_curves",
        action="store_const",
        const="endpoints",
        default="flatten",
        help="SVG: a curved segment counts by its end point only, as a control polygon (default: flattened); "
        "e.g. --svg-endpoints",
    )
    smooth.add_argument(
        "--max-points",
        type=int,
        default=DEFAULT_MAX_POINTS,
        help=f"point budget of the whole output, checked before any work (default "
        f"{DEFAULT_MAX_POINTS}); e.g. --max-points 1000000",
    )
    smooth.add_argument(
        "--from",
        dest="from_format",
        choices=formats,
        help="input format when the extension does "
        "not tell (stdin: GeoJSON, SVG and DXF are recognised); e.g. --from geojson",
    )
    smooth.add_argument(
        "--to",
        dest="to_format",
        choices=formats,
        help="output format when the extension does not tell (stdout); e.g. --to svg",
    )
    smooth.add_argument(
        "--arcs",
        action="store_true",
        help="write the limit curve as arcs and segments within --tolerance of it (.svg, .dxf, .gcode/.nc, "
        ".wkt); e.g. --arcs --tolerance 0.01",
    )
    smooth.add_argument(
        "--dxf-entities",
        action="store_true",
        help="DXF arcs as ARC and LINE entities, not polyline bulges; e.g. --arcs --dxf-entities",
    )
    smooth.add_argument(
        "--units",
        choices=("mm", "in"),
        default="mm",
        help="G-code and DXF: the drawing's units, G21 or G20, $INSUNITS 4 or 1 (default mm); e.g. --units in",
    )
    smooth.add_argument(
        "--feed", type=float, default=600.0, help="G-code: cutting feed per minute (default 600); e.g. --feed 800"
    )
    smooth.add_argument(
        "--z-safe", type=float, default=5.0, help="G-code: height for rapid moves (default 5); e.g. --z-safe 3"
    )
    smooth.add_argument(
        "--z-cut", type=float, default=-1.0, help="G-code: cutting depth (default -1); e.g. --z-cut -0.5"
    )
    smooth.add_argument(
        "--engine",
        choices=("local", "dask"),
        default="local",
        help="datasets (.parquet, .gpkg, .shp, .fgb): smooth here, or on a Dask cluster (needs circlecut[dask]); "
        "e.g. --engine dask",
    )
    smooth.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="--engine dask: the scheduler of a running cluster (default: a local cluster of processes); "
        "e.g. --scheduler tcp://10.0.0.5:8786",
    )
    smooth.add_argument(
        "--workers",
        type=int,
        help="--engine dask without --scheduler: worker processes of the local cluster (default: one per "
        "core); e.g. --workers 2",
    )
    smooth.add_argument("-q", "--quiet", action="store_true", help="no progress bar on stderr; e.g. -q")

    info = sub.add_parser("info", help="count the curves and vertices of a file and the points per level")
    info.add_argument("input", help=f"input file ({extensions}), or - for stdin; e.g. shapes.svg")
    info.add_argument(
        "--scheme", default="lian4", help="scheme for the point counts (default lian4); e.g. --scheme quintic"
    )
    info.add_argument("--levels", type=int, default=8, help="levels to count (default 8); e.g. --levels 10")
    info.add_argument("--open", action="store_true", help='JSON/CSV curves without "closed" are open')
    info.add_argument("--no-keep-ends", dest="keep_ends", action="store_false", help="count open curves with free ends")
    info.add_argument("--flatten-tolerance", type=float, help="SVG: flatten curved segments to this distance")
    info.add_argument("--from", dest="from_format", choices=formats, help="input format; e.g. --from csv")

    demo = sub.add_parser(
        "demo", help="draw the bundled shapes with lian4, the circle splines and the classic schemes; the gallery"
    )
    demo.add_argument("outdir", nargs="?", default="out", help="folder to write into (default out)")
    demo.add_argument("--editor", help="link the pages to the curve editor at this address (relative to outdir)")

    gallery = sub.add_parser("gallery", help="redraw every figure of the paper as SVG and PNG (needs matplotlib)")
    gallery.add_argument("outdir", help="folder to write into")
    gallery.add_argument("--editor", help="link the index page to the curve editor at this address")

    findings = sub.add_parser("findings", help="measure every scheme and write the findings as Markdown")
    findings.add_argument("output", help="file to write, e.g. findings.md")
    return parser


def _scheme_options(parser: argparse.ArgumentParser) -> None:
    """One option per parameter name of the registry, its help from the registry's docs."""
    seen: dict[str, list[dict[str, Any]]] = {}
    for info in registry():
        for param in info["params"]:
            seen.setdefault(param["name"], []).append({**param, "scheme": info["name"]})
    for name, uses in seen.items():
        takers = ", ".join(f"{u['scheme']} (default {u['default']:g})" for u in uses)
        example = uses[0]["default"]
        parser.add_argument(
            f"--{name}",
            type=float,
            dest=f"param_{name}",
            help=f"{uses[0]['doc']}; {uses[0]['range']['text']}; for {takers}; e.g. --{name} {example:g}",
        )


def _schemes_table(width: int | None = None) -> str:
    """The registry as a table that fits ``width`` columns (the terminal's): one row per scheme, then
    its summary, sources and caveats wrapped beneath it."""
    width = max(width or shutil.get_terminal_size((100, 24)).columns, 40)
    rows = [("name", "arity", "kind", "interpolating", "preserves", "parameters")]
    notes = []
    for info in registry():
        params = ", ".join(f"{p['name']}={p['default']:g}" for p in info["params"]) or "-"
        rows.append(
            (
                info["name"],
                str(info["arity"]),
                "linear" if info["linear"] else "nonlinear",
                "yes" if info["interpolating"] else "no",
                info["preserves"],
                params,
            )
        )
        equations = info["equations"]
        source = f"the paper's equations {equations}" if equations.startswith("(") else equations
        notes.append([f"{info['summary']} ({source})", *(f"caveat: {c}" for c in info["caveats"])])
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(rows[0], widths)).rstrip()]
    for row, note in zip(rows[1:], notes):
        lines.append("  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip())
        for text in note:
            lines.extend(
                textwrap.wrap(
                    text, width - 1, initial_indent="    ", subsequent_indent="      ", break_on_hyphens=False
                )
            )
    return "\n".join(lines) + "\n"


def _named_format(args: argparse.Namespace) -> str | None:
    """The input format that --from or the file's extension names; None for standard input."""
    return args.from_format or (None if args.input == "-" else format_of(args.input))


def _read(args: argparse.Namespace) -> tuple[Any, str]:
    """The input document and its format (a JSON format as its content says), with a progress line
    for a large input; Ctrl-C while it is read ends the command at once (``_only_reading``)."""
    progress = Progress(quiet=getattr(args, "quiet", False))
    with _only_reading():
        document, source = _parse(args, progress)
    progress.close()
    return document, source


#: Whether Ctrl-C may end the command at once while it only reads (the command line itself, not
#: ``main(argv)`` called from Python).
_EXIT_AT_ONCE = False


@contextlib.contextmanager
def _only_reading() -> Iterator[None]:
    """While the command has only read, Ctrl-C ends it at once with status 130: also inside a long
    native call that does not return to Python between its steps (the parse of a 300 MB JSON file
    takes half a minute), as nothing is yet written. Python's handler is back afterwards."""
    previous = signal.getsignal(signal.SIGINT)
    at_once = (
        _EXIT_AT_ONCE
        and threading.current_thread() is threading.main_thread()
        and previous is signal.default_int_handler
        and _native.exit_on_interrupt("circlecut: interrupted\n")
    )
    try:
        yield
    finally:
        if at_once:
            signal.signal(signal.SIGINT, previous)


def _parse(args: argparse.Namespace, progress: Progress) -> tuple[Any, str]:
    known = _named_format(args)
    text = read_text(args.input, progress.read)
    progress.parsing(len(text))
    source = known or detect(text)
    settings = ReadSettings(
        default_closed=not args.open,
        flatten_tolerance=args.flatten_tolerance,
        topology=getattr(args, "topology", True),
        svg_curves=getattr(args, "svg_curves", "flatten"),
    )
    try:
        document = read(text, source, settings)
    except FormatError as error:
        if known is None and source == "csv":
            # CSV is the last guess for text that looks like nothing else: say so, not only what
            # the CSV reader found.
            raise FormatError(
                f"standard input is not GeoJSON, TopoJSON, JSON curves, SVG or DXF, and not CSV either "
                f"({error}); name its format with --from"
            ) from None
        raise
    return document, document.format or source


def _params(args: argparse.Namespace) -> dict[str, float]:
    return {k[len("param_") :]: v for k, v in vars(args).items() if k.startswith("param_") and v is not None}


def _design(curves: list[Any]) -> dict[str, Any] | None:
    """The settings a design file carries (the editor's "Save design": ``{"points": ..., "design":
    {"scheme", "params", "levels"}}``), taken off its curves, which are its control polygons."""
    found = [curve.extra.pop("design") for curve in curves if "design" in curve.extra]
    if not found:
        return None
    if any(d != found[0] for d in found) or len(found) != len(curves):
        raise InputError("the curves carry different designs: smooth them one file at a time")
    design = found[0]
    if not isinstance(design, dict):
        raise InputError(f'"design" must be an object with "scheme", "params" and "levels", got {design!r:.40}')
    name, params, levels = design.get("scheme"), design.get("params", {}), design.get("levels")
    if name is not None and not isinstance(name, str):
        raise InputError(f'design: "scheme" must be a scheme name, got {name!r:.40}')
    if not isinstance(params, dict) or not all(
        isinstance(v, (int, float)) and not isinstance(v, bool) for v in params.values()
    ):
        raise InputError(f'design: "params" must map parameter names to numbers, got {params!r:.60}')
    if levels is not None and (not isinstance(levels, int) or isinstance(levels, bool)):
        raise InputError(f'design: "levels" must be a whole number, got {levels!r:.40}')
    return {"scheme": name, "params": params, "levels": levels}


def _settings(args: argparse.Namespace, design: dict[str, Any] | None) -> tuple[str, dict[str, float], int | None]:
    """Scheme, parameters and levels: the command line's, else the design file's, else the defaults.
    A design's parameters belong to its scheme, and go when the command line names another."""
    name = args.scheme or (design or {}).get("scheme") or "lian4"
    params = dict(design["params"]) if design and name == (design["scheme"] or "lian4") else {}
    params.update(_params(args))
    levels = args.levels
    if design and levels is None and args.tolerance is None and args.max_segment is None:
        levels = design["levels"]
    return name, params, levels


def _options(args: argparse.Namespace, levels: int | None) -> Options:
    return Options(
        levels=levels,
        tolerance=args.tolerance,
        max_segment=args.max_segment,
        keep_ends=args.keep_ends,
        keep_corners=args.keep_corners,
        corners=tuple(args.corners) if args.corners is not None else None,
        max_points=args.max_points,
        topology=args.topology,
        snap=args.snap,
        on_invalid=args.on_invalid,
    )


def _smooth(args: argparse.Namespace) -> None:
    if datasets.kind(args.input) or datasets.kind(args.output):
        name, params, levels = _settings(args, None)
        _smooth_dataset(args, make_scheme(name, **params), _options(args, levels))
        return
    if args.engine != "local" or args.scheduler is not None or args.workers is not None:
        raise InputError("--engine dask, --scheduler and --workers are for datasets: .parquet, .gpkg, .shp, .fgb")
    document, source = _read(args)
    name, params, levels = _settings(args, _design(document.curves))
    chosen = make_scheme(name, **params)
    options = _options(args, levels)
    target = format_of(args.output, args.to_format, fallback=source)
    machine = Machine(
        units=args.units,
        feed=args.feed,
        z_safe=args.z_safe,
        z_cut=args.z_cut,
        header=f"circlecut {__version__}: {name}, "
        + (f"arcs within {args.tolerance}" if args.arcs else f"levels {levels or 1}"),
        tolerance=args.tolerance if args.arcs else None,
    )
    settings = WriteSettings(dxf_entities=args.dxf_entities, machine=machine)
    progress = Progress(quiet=args.quiet)
    report = Report()
    if args.arcs:
        _arcs(document, chosen, options, target, progress, report)
    else:
        smooth_curves(
            document.curves,
            chosen,
            options=options,
            progress=progress.update,
            report=report,
            shared=document.shares_borders,
        )
    progress.close()
    writing = Progress(quiet=args.quiet)
    write_atomic(args.output or "-", convert_chunks(document, target, args.precision, settings), writing.written)
    writing.close()
    notes = getattr(document, "notes", None)
    if notes and not args.quiet:
        left = ", ".join(f"{count} {kind}{'s' if count > 1 else ''}" for kind, count in notes.items())
        sys.stderr.write(f"circlecut: left as they are: {_printable(left)}\n")
    if report.held_back and not args.quiet:
        sys.stderr.write(
            f"circlecut: {report.held_back} of {report.jobs} curves or arcs held back below their level to stay "
            f"valid (first: {_printable(report.held_back_labels[0])})\n"
        )


def _arcs(document: Any, chosen: Any, options: Options, target: str, progress: Any, report: Report) -> None:
    """Every curve of the document as the arc spline of its limit curve (``circlecut.arcs``), a
    map's shared borders fitted once; the curve's points become a polyline through the arcs."""
    require_arcs(target)
    if options.tolerance is None:
        raise InputError("--arcs needs --tolerance: the distance the arcs may keep from the limit curve")
    if options.levels is not None or options.max_segment is not None:
        raise InputError("--arcs fits the limit curve within --tolerance: give no --levels or --max-segment")
    limit_document(chosen, document, options, progress=progress.update, report=report)


def _smooth_dataset(args: argparse.Namespace, chosen: Any, options: Options) -> None:
    """A GIS dataset smoothed into another (``formats.datasets``), here or on a Dask cluster; errors
    name the input file."""
    if not (datasets.kind(args.input, also=True) and datasets.kind(args.output, also=True)):
        raise InputError(
            f"a dataset is read from and written to a dataset ({', '.join(datasets.KINDS)}, or .geojson): "
            f"give -o out.parquet, say (got {args.input} and {args.output or 'stdout'})"
        )
    if args.arcs:
        raise InputError(f"{args.output}: the dataset formats have no arcs: give -o .svg, .dxf, .gcode or .wkt")
    most = 4 * (os.cpu_count() or 1)  # processes beyond that only wait for a core
    if args.workers is not None and not 1 <= args.workers <= most:
        raise InputError(f"--workers must be from 1 to {most} (4 per core), got {args.workers}")
    if args.engine != "dask" and (args.scheduler is not None or args.workers is not None):
        raise InputError("--scheduler and --workers go with --engine dask")
    with warnings.catch_warnings():
        # The readers warn of NaN coordinates and the like: the error that follows says it in one line.
        warnings.simplefilter("ignore", RuntimeWarning)
        try:
            if args.engine == "dask":
                import logging

                from .integrations import dask as dask_engine

                # Ctrl-C leaves distributed's pending tasks unread, and asyncio would print each one's
                # traceback as the process ends: the command's own line says it was interrupted.
                logging.getLogger("asyncio").setLevel(logging.CRITICAL + 1)

                dask_engine.smooth_file(
                    args.input, args.output, chosen, options, scheduler=args.scheduler, workers=args.workers
                )
                if os.path.isdir(args.output) and not args.quiet:
                    parts = sum(name.endswith(".parquet") for name in os.listdir(args.output))
                    sys.stderr.write(
                        f"circlecut: {_printable(args.output)} is a folder of {parts} Parquet parts, one per "
                        "partition, as Dask writes a dataset (geopandas and pyarrow read the folder)\n"
                    )
                return
            from .integrations import shapely as shapely_integration

            frame = datasets.read(args.input)
            datasets.write(shapely_integration.smooth(frame, chosen, options=options), args.output)
        except InputError as exc:
            if exc.source is not None:
                raise
            raise in_source(exc, args.input) from None


def _info(args: argparse.Namespace) -> str:
    chosen = make_scheme(args.scheme)
    levels = as_levels(args.levels)
    document, source = _read(args)
    curves = document.curves
    closed = sum(bool(c.closed) for c in curves)
    sizes = [len(c.points) for c in curves]
    totals = [0] * (levels + 1)
    for curve, n in zip(curves, sizes):
        counts = chosen.level_sizes(n, levels, closed=curve.closed, keep_ends=args.keep_ends, max_points=2**62)
        totals = [t + c for t, c in zip(totals, counts)]
    named = _named_format(args)
    found = source if named in (None, source) else f"{source} (by its content; the name says {named})"
    lines = [
        f"{args.input}: {found}, {len(curves)} curves ({closed} closed, {len(curves) - closed} open), "
        f"{sum(sizes)} vertices" + (f" ({min(sizes)} to {max(sizes)} per curve)" if sizes else "")
    ]
    lines.append(f"points per level with {chosen.name}:")
    lines.extend(f"  level {level:2d}: {total:>14,d}" for level, total in enumerate(totals))
    return "\n".join(lines) + "\n"


class Progress:
    """A progress bar on stderr for runs longer than about a second: none when stderr is not a terminal
    or with --quiet."""

    DELAY = 1.0

    def __init__(self, quiet: bool = False, stream: TextIO | None = None, clock: Any = time.monotonic):
        self.stream = stream or sys.stderr
        self.enabled = not quiet and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.clock, self.start, self.shown = clock, clock(), False

    def _due(self) -> bool:
        return self.enabled and self.clock() - self.start >= self.DELAY

    def update(self, done: float, total: int) -> None:
        if not self._due():
            return
        width = 30
        filled = int(width * done / max(total, 1))
        self.stream.write(f"\rsmoothing [{'#' * filled}{'.' * (width - filled)}] {int(done)}/{total} curves")
        self.stream.flush()
        self.shown = True

    #: Text of this many characters or more takes long enough to parse that the line says so at once.
    LARGE = 20_000_000

    def read(self, done: int, total: int | None) -> None:
        """How much of the input is read, in bytes (``total`` None: standard input)."""
        if not self._due():
            return
        whole = f" of {total / 1e6:,.0f}" if total is not None else ""
        self.stream.write(f"\rreading {done / 1e6:,.0f}{whole} MB   ")
        self.stream.flush()
        self.shown = True

    def parsing(self, characters: int) -> None:
        """The input read, its parse begins: said at once when it is large, as the parse itself
        cannot report."""
        if not (self.enabled and (characters >= self.LARGE or self._due())):
            return
        self.stream.write(f"\rreading {characters / 1e6:,.0f} MB: parsing it   ")
        self.stream.flush()
        self.shown = True

    def written(self, characters: int) -> None:
        """How much of the output is written: a count, as the whole is not known before."""
        if not self._due():
            return
        self.stream.write(f"\rwriting {characters / 1e6:,.0f} MB   ")
        self.stream.flush()
        self.shown = True

    def close(self) -> None:
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()


def _run(args: argparse.Namespace) -> None:
    if args.command == "schemes":
        sys.stdout.write(json.dumps(registry(), indent=1) + "\n" if args.json else _schemes_table())
    elif args.command == "smooth":
        _smooth(args)
    elif args.command == "info":
        sys.stdout.write(_info(args))
    elif args.command == "demo":
        from .paper.demo import write_demo

        paths = write_demo(args.outdir, editor=args.editor)
        print(f"{len(paths)} files in {args.outdir}, open {paths[-1]}")
    elif args.command == "gallery":
        from .paper.gallery import write_gallery

        paths = write_gallery(args.outdir, editor=args.editor)
        print(f"{len(paths)} files in {args.outdir}, open {paths[-1]}")
    elif args.command == "findings":
        from .paper.findings import write_findings

        print(write_findings(args.output))


#: What the command asks of glibc's allocator (``mallopt``): blocks of up to 32 MiB (its largest
#: threshold) from the heap instead of fresh mappings, and freed memory kept, up to 1 GiB at the top
#: of the heap. A dataset run makes and drops many large arrays; each fresh mapping faults every
#: page in again, which on a virtual machine cost 10-20% of a coverage's run (measured with
#: ``bench/run.py`` (h)). The memory is the process's until it exits, as it is with the peak.
_MALLOPT = {-3: 32 << 20, -1: 1 << 30, -2: 64 << 20}  # M_MMAP_THRESHOLD, M_TRIM_THRESHOLD, M_TOP_PAD


def _keep_freed_memory() -> None:
    """``_MALLOPT`` where the C library is glibc; elsewhere nothing."""
    if not sys.platform.startswith("linux"):
        return
    import ctypes

    with contextlib.suppress(OSError, AttributeError):
        mallopt = ctypes.CDLL(None).mallopt
        for option, value in _MALLOPT.items():
            mallopt(option, value)


def main(argv: Sequence[str] | None = None) -> int:
    """The command; returns its exit status (0 done, 1 internal error, 2 bad input, 130 interrupted)."""
    global _EXIT_AT_ONCE
    _EXIT_AT_ONCE = argv is None
    _keep_freed_memory()
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _warning_line
            args = _parser().parse_args(argv)
            _run(args)
    except (InputError, MissingDependencyError) as exc:
        budget = "; --max-points sets the budget" if isinstance(exc, TooManyPointsError) else ""
        return _fail(f"error: {_in_flags(str(exc))}{budget}", 2)
    except BrokenPipeError:
        return 0
    except OSError as exc:
        return _fail(f"error: {exc.strerror if exc.filename is None and exc.strerror else exc}", 2)
    except MemoryError as exc:
        return _fail(f"error: out of memory ({str(exc) or 'the result does not fit'})", 2)
    except KeyboardInterrupt:
        return _fail("interrupted", 130)
    except (InternalError, Exception) as exc:  # a bug: one line, and a request for a report
        return _fail(f"internal error: {type(exc).__name__}: {exc} (a bug: please report it with the input)", 1)
    return 0


def _flags() -> set[str]:
    """The long options of every command, e.g. ``--max-segment``."""
    found: set[str] = set()
    for action in _parser()._actions:
        for command in getattr(action, "choices", None) or {}:
            sub = action.choices[command]  # type: ignore[index]
            found.update(o for a in getattr(sub, "_actions", ()) for o in a.option_strings if o.startswith("--"))
    return found


def _in_flags(message: str) -> str:
    """A message of the library's, which names its Python arguments (``max_segment``), in the words
    of the command line (``--max-segment``): a name of two words or more that is an option."""
    flags = _flags()

    def flag(match: re.Match[str]) -> str:
        option = "--" + match.group(0).replace("_", "-")
        return option if option in flags else match.group(0)

    return re.sub(r"(?<![\w.-])[a-z]+(?:_[a-z]+)+(?![\w(])", flag, message)


def _warning_line(message: Warning | str, *_: Any, **__: Any) -> None:
    """A library's warning (pyogrio's, numpy's, GEOS's) as one line, without its file and line."""
    with contextlib.suppress(OSError, AttributeError):  # stderr closed
        sys.stderr.write(f"circlecut: warning: {_printable(str(message))}\n")


def _printable(text: str) -> str:
    """``text`` on one line that a terminal shows as it is: whitespace runs as one space, and every
    other control character (an escape sequence from a file's names, say) spelled out (``\\x1b``)."""
    text = " ".join(str(text).split())
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def _fail(message: str, status: int) -> int:
    text = _printable(message)
    try:
        sys.stderr.write(f"circlecut: {text}\n")
        sys.stderr.flush()
    except (OSError, AttributeError):  # stderr closed (2>&-): the status says it
        pass
    return status


if __name__ == "__main__":
    sys.exit(main())
