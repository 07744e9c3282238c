"""The ``circlecut`` command: ``schemes``, ``smooth``, ``demo``, ``gallery``, ``findings``."""

from __future__ import annotations

import argparse
import json
import sys

from . import __version__
from ._api import scheme as make_scheme, schemes, subdivide
from ._io import DOCUMENTS, FORMATS, READERS, WRITERS, Document, format_of, write_atomic
from ._native import InputError
from ._scheme import DEFAULT_MAX_POINTS

EXAMPLES = """examples:
  circlecut smooth square.json -o round.json --scheme lian4 --levels 6
  circlecut smooth - --levels 4 < polygon.json > smooth.json
  circlecut smooth lines.csv -o lines.json --open --scheme chaikin --levels 3
  circlecut smooth square.json --scheme lian4 --kappa 0.9 --levels 5
  circlecut smooth countries.geojson -o smooth.geojson --levels 4
"""


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line on stderr, exit status 2."""

    def error(self, message):
        sys.stderr.write(f"{self.prog}: error: {message} (see {self.prog} --help)\n")
        sys.exit(2)


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="circlecut", description="Curves by subdivision: circles from polygons.",
                     epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"circlecut {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    sub.add_parser("schemes", help="list the schemes and their parameters")

    smooth = sub.add_parser("smooth", help="subdivide curves from a file or stdin",
                            epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    smooth.add_argument("input", help="input file (.json, .csv or .geojson), or - for stdin")
    smooth.add_argument("-o", "--output", help="output file (written atomically); stdout if absent")
    smooth.add_argument("--scheme", default="lian4", help="scheme name (default lian4; see 'circlecut schemes')")
    smooth.add_argument("--levels", type=int, help="levels of subdivision (default 1)")
    smooth.add_argument("--tolerance", type=float,
                        help="instead of --levels: the fewest levels within this distance of the next, e.g. 0.01")
    smooth.add_argument("--max-segment", type=float,
                        help="instead of --levels: level until no edge is longer than this, e.g. 0.5")
    smooth.add_argument("--open", action="store_true", help="curves without a \"closed\" member are open")
    smooth.add_argument("--no-keep-ends", dest="keep_ends", action="store_false",
                        help="let open curves' ends move (default: they stay fixed)")
    smooth.add_argument("--kappa", type=float, help="lian4 radius factor (default 1)")
    smooth.add_argument("--eps", type=float, help="lian4 turn threshold (default 1e-12)")
    smooth.add_argument("--w", type=float, help="tension of dlg4, lian3, lian3b")
    smooth.add_argument("--max-points", type=int, default=DEFAULT_MAX_POINTS,
                        help=f"point budget per curve (default {DEFAULT_MAX_POINTS})")
    smooth.add_argument("--from", dest="from_format", choices=FORMATS, help="input format")
    smooth.add_argument("--to", dest="to_format", choices=FORMATS, help="output format")

    demo = sub.add_parser("demo", help="draw the bundled shapes with every classic scheme as SVG")
    demo.add_argument("outdir", nargs="?", default="out", help="folder to write into (default out)")

    gallery = sub.add_parser("gallery", help="redraw every figure of the paper as SVG and PNG (needs matplotlib)")
    gallery.add_argument("outdir", help="folder to write into")
    gallery.add_argument("--editor", help="link the index page to the curve editor at this address")

    findings = sub.add_parser("findings", help="measure every scheme and write the findings as Markdown")
    findings.add_argument("output", nargs="?", default="docs/findings.md", help="file to write (default docs/findings.md)")
    return parser


def _schemes_table() -> str:
    rows = [("name", "arity", "kind", "interpolating", "preserves", "equations", "parameters")]
    for info in schemes():
        params = ", ".join(f"{p['name']}={p['default']:g}" for p in info["params"]) or "-"
        rows.append((info["name"], str(info["arity"]), "linear" if info["linear"] else "nonlinear",
                     "yes" if info["interpolating"] else "no", info["preserves"], info["equations"], params))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    return "\n".join("  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows) + "\n"


def _smooth(args) -> None:
    params = {k: v for k, v in (("kappa", args.kappa), ("eps", args.eps), ("w", args.w)) if v is not None}
    chosen = make_scheme(args.scheme, **params)
    source = format_of(args.input, args.from_format)
    target = format_of(args.output, args.to_format, fallback=source)
    if args.input == "-":
        text = sys.stdin.read()
    else:
        try:
            with open(args.input, encoding="utf-8") as handle:
                text = handle.read()
        except (OSError, UnicodeDecodeError) as exc:
            raise InputError(f"cannot read {args.input}: {getattr(exc, 'strerror', None) or exc}") from None
    if source in DOCUMENTS or target in DOCUMENTS:
        if source != target:
            raise InputError(f"{source} input cannot be written as {target} (GeoJSON in, GeoJSON out)")
        from .geojson import smooth as smooth_geojson

        if args.tolerance is not None or args.max_segment is not None:
            raise InputError("--tolerance and --max-segment do not apply to GeoJSON yet: give --levels")
        result = json.dumps(smooth_geojson(text, chosen, 1 if args.levels is None else args.levels, keep_ends=args.keep_ends,
                                           max_points=args.max_points), separators=(",", ":"), allow_nan=False)
        _emit(args.output, result + "\n")
        return
    doc = READERS[source](text, default_closed=not args.open)
    many = len(doc.curves) > 1
    for i, curve in enumerate(doc.curves):
        try:
            out = subdivide(curve.points, chosen, args.levels, curve.closed, keep_ends=args.keep_ends,
                            max_points=args.max_points, tolerance=args.tolerance, max_segment=args.max_segment)
        except InputError as exc:
            raise InputError(f"curve {i}: {exc}" if many else str(exc)) from None
        curve.points = out.tolist()
    _emit(args.output, WRITERS[target](Document(doc.curves, doc.form)))


def _emit(output: str | None, text: str) -> None:
    if output:
        write_atomic(output, text)
    else:
        sys.stdout.write(text)


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command == "schemes":
            sys.stdout.write(_schemes_table())
        elif args.command == "smooth":
            _smooth(args)
        elif args.command == "demo":
            from .demo import write_demo

            for path in write_demo(args.outdir):
                print(path)
        elif args.command == "gallery":
            from .gallery import write_gallery

            paths = write_gallery(args.outdir, editor=args.editor)
            print(f"{len(paths)} files in {args.outdir}, open {paths[-1]}")
        elif args.command == "findings":
            from .findings import write_findings

            print(write_findings(args.output))
    except InputError as exc:
        sys.stderr.write(f"circlecut: error: {exc}\n")
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
