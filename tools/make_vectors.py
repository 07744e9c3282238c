"""Writes, from the core's registry through the Python bindings, every file the other languages read:

    make vectors        # or: .venv/bin/python tools/make_vectors.py tests/vectors

- ``tests/vectors/<scheme>.json``: golden vectors of every scheme, closed and open, on a few shapes
  (convex, non-convex, with repeated vertices, an open spiral, a two-point segment), 3 levels, full
  precision (the shortest text that reads back to the same float64). The Rust, Python and TypeScript
  suites check them; regenerate them only when a rule changes on purpose, and review the diff.
- ``tests/vectors/arcs/fit.json``: golden vectors of the arc fitter, which the TypeScript port replays;
- ``web/src/registry.ts``: the registry, tolerances, error messages and version as a typed module;
- ``web/src/rules/index.ts``: each nonlinear scheme's TypeScript rule, by name;
- ``web/src/presets.json``: the paper's shapes for the editor;
- ``hosts/inkscape/circlecut_smooth.inx``: the Inkscape extension's dialog, its schemes the registry's;
- the ``version`` of ``web/package.json`` and of ``crates/circlecut-pg/Cargo.toml``: the one
  version, the crate's.

``--check`` writes nothing and exits 1 if any of these files differs from what it would write.
"""

from __future__ import annotations

import json
import math
import os
import re
import sys
from typing import Any

import numpy as np

import circlecut
import circlecut.paper.shapes as E
from circlecut import _native
from circlecut.paper.shapes import NONCONVEX_PENTAGON, SCALENE_TRIANGLE, SPIRAL_OPEN, SQUARE, T_SHAPE

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), ".."))
LEVELS = 3
SEGMENT = np.array([[0.0, 0.0], [3.0, 1.0]])

CASES = [
    ("square", SQUARE, True, True),
    ("scalene_triangle", SCALENE_TRIANGLE, True, True),
    ("nonconvex_pentagon", NONCONVEX_PENTAGON, True, True),
    ("t_shape_repeated_vertices", T_SHAPE, True, True),
    ("spiral_open", SPIRAL_OPEN[:8], False, True),
    ("spiral_open_free_ends", SPIRAL_OPEN[:8], False, False),
    ("nonconvex_pentagon_open", NONCONVEX_PENTAGON, False, True),
    ("segment", SEGMENT, False, True),
]

#: Extra parameter values checked for some schemes, beside the defaults.
VARIANTS = {
    "lian4": [{"kappa": 0.5}, {"kappa": 1.1}],
    "dlg4": [{"w": 0.1}],
    "lian3": [{"w": 0.25}],
    "lian3b": [{"w": 0.3}],
    "circle_spline": [{"degree": 2}, {"degree": 5}],
    "incircle_spline": [{"degree": 2}, {"degree": 5}],
}

#: The editor's presets: the paper's shapes, from circlecut.paper.shapes (one source for every language).
PRESETS = [
    ("square", "Square", E.SQUARE, True),
    ("scalene_triangle", "Scalene triangle", E.SCALENE_TRIANGLE, True),
    ("tangential_pentagon", "Tangential pentagon", E.TANGENTIAL_PENTAGON, True),
    ("regular_hexagon", "Regular hexagon", E.REGULAR_HEXAGON, True),
    ("star_5_2", "Regular star {5/2}", E.STAR, True),
    ("irregular_star", "Irregular star", E.IRREGULAR_STAR, True),
    ("t_shape", "T-shape, repeated vertices", E.T_SHAPE, True),
    ("nonconvex_pentagon", "Non-convex pentagon", E.NONCONVEX_PENTAGON, True),
    ("cross", "Cross", E.CROSS, True),
    ("spiral_open", "Spiral (open)", E.SPIRAL_OPEN, False),
    ("impulse_one", "Impulse, one point (open)", E.IMPULSE_ONE, False),
    ("impulse_two", "Impulse, two points (open)", E.IMPULSE_TWO, False),
]

GENERATED = "Written by tools/make_vectors.py (make vectors) from the core's registry: do not edit."


def vectors_for(info: dict[str, Any]) -> dict[str, Any]:
    cases = []
    for params in [{}] + VARIANTS.get(info["name"], []):
        chosen = circlecut.scheme(info["name"], **params)
        for name, points, closed, keep_ends in CASES:
            if len(points) < chosen.min_points(closed=closed, keep_ends=keep_ends):
                continue  # an open polygon too short for a high degree: refused, no curve to hold
            out = chosen.subdivide(points, LEVELS, closed=closed, keep_ends=keep_ends)
            suffix = "".join(f"_{k}_{v:g}" for k, v in params.items())
            cases.append(
                {
                    "name": name + suffix,
                    "closed": closed,
                    "keep_ends": keep_ends,
                    "levels": LEVELS,
                    "params": params,
                    "input": points.tolist(),
                    "output": out.tolist(),
                }
            )
    defaults = {p["name"]: p["default"] for p in info["params"]}
    return {"scheme": info["name"], "defaults": defaults, "generator": "tools/make_vectors.py", "cases": cases}


def _camel(key: str) -> str:
    head, *rest = key.split("_")
    return head + "".join(part.title() for part in rest)


def _ts(value: Any, indent: int = 0, camel: bool = False) -> str:
    """A TypeScript literal: JSON with Infinity, keys in camelCase when ``camel``."""
    pad = "  " * indent
    if isinstance(value, dict):
        if not value:
            return "{}"
        items = [f"{pad}  {_camel(k) if camel else k}: {_ts(v, indent + 1, camel)}," for k, v in value.items()]
        return "{\n" + "\n".join(items) + f"\n{pad}}}"
    if isinstance(value, (list, tuple)):
        if not value:
            return "[]"
        if all(not isinstance(v, (dict, list, tuple)) for v in value):
            return "[" + ", ".join(_ts(v) for v in value) + "]"
        return "[\n" + "\n".join(f"{pad}  {_ts(v, indent + 1, camel)}," for v in value) + f"\n{pad}]"
    if isinstance(value, float) and value == float("inf"):
        return "Infinity"
    return json.dumps(value, ensure_ascii=False)


def web_registry() -> str:
    """web/src/registry.ts: the registry as typed data (no imports, so every module may read it)."""
    schemes = circlecut.schemes()
    templates = dict(_native.error_templates())
    return f"""// {GENERATED}
/** The core's registry of built-in schemes, its tolerances and its error messages. */

export type Preserves = "incircle" | "circumcircle" | "none";

/** The values a parameter may take: an interval, each end open or closed, whole numbers when `integer`. */
export interface ParamRange {{
  readonly low: number;
  readonly high: number;
  readonly lowOpen: boolean;
  readonly highOpen: boolean;
  readonly integer: boolean;
  readonly text: string;
}}

export interface ParamInfo {{
  readonly name: string;
  readonly default: number;
  readonly range: ParamRange;
  readonly doc: string;
}}

/** One weight of a linear mask: `weight + slope · w` at `offset` from vertex P_k (`w`: the scheme's parameter). */
export type Tap = readonly [offset: number, weight: number, slope: number];

export interface SchemeInfo {{
  readonly name: string;
  readonly summary: string;
  readonly arity: number;
  readonly vertexSlots: number;
  readonly linear: boolean;
  readonly interpolating: boolean;
  readonly preserves: Preserves;
  readonly equations: string;
  readonly caveats: readonly string[];
  readonly evidence: readonly string[];
  readonly masks: readonly (readonly Tap[])[] | null;
  readonly params: readonly ParamInfo[];
}}

export const VERSION = {json.dumps(circlecut.__version__)};

export const SCHEMES: readonly SchemeInfo[] = {_ts(schemes, camel=True)};

export const THRESHOLDS = {_ts(circlecut.THRESHOLDS)} as const;

/** Every error kind of the core and its message: `{{field}}` stands for the field's text. */
export const MESSAGES = {_ts(templates)} as const;

export type ErrorKind = keyof typeof MESSAGES;
"""


def web_rules() -> str:
    """web/src/rules/index.ts: every nonlinear scheme's rule (web/src/rules/<name>.ts), by name."""
    names = [s["name"] for s in circlecut.schemes() if not s["linear"]]
    imports = "\n".join(f'import {{ rule as {_camel(n)} }} from "./{n}.js";' for n in names)
    table = "\n".join(f"  {n}: {_camel(n)}," for n in names)
    return f"""// {GENERATED}
import type {{ LocalRule }} from "../local.js";
import type {{ PairRule }} from "../pairs.js";
{imports}

export type Params = Readonly<Record<string, number>>;

/** The rule of each nonlinear scheme for (checked) parameter values: a local or a point-normal rule. */
export const RULES: Readonly<Record<string, (params: Params) => LocalRule<unknown> | PairRule>> = {{
{table}
}};
"""


def web_presets() -> dict[str, Any]:
    return {
        "generator": "tools/make_vectors.py",
        "presets": [
            {"name": name, "label": label, "points": points.tolist(), "closed": closed}
            for name, label, points, closed in PRESETS
        ],
    }


def _pieces(array: np.ndarray) -> list[list[float | None]]:
    """Pieces as JSON: a segment's centre (NaN) as null."""
    return [[None if math.isnan(v) else float(v) for v in row] for row in array.tolist()]


def _rounded_rectangle(width: float = 40, height: float = 20, r: float = 5) -> np.ndarray:
    """A rectangle with corners rounded by quarter circles: each corner at 18 points 5° apart, each
    side at points 0.5 apart (8 pieces, exactly)."""
    signs = [(1, 1), (-1, 1), (-1, -1), (1, -1)]
    centres = [np.array([sx * (width / 2 - r), sy * (height / 2 - r)]) for sx, sy in signs]
    points = []
    for k, centre in enumerate(centres):
        start, finish = k * np.pi / 2, (k + 1) * np.pi / 2
        points += [centre + r * np.array([np.cos(a), np.sin(a)]) for a in start + np.radians(np.arange(0, 90, 5))]
        # The side from this corner's end to the next corner's start.
        a = centre + r * np.array([np.cos(finish), np.sin(finish)])
        b = centres[(k + 1) % 4] + r * np.array([np.cos(finish), np.sin(finish)])
        steps = round(float(np.hypot(*(b - a))) / 0.5)
        points += [a + (b - a) * t for t in np.arange(steps) / steps]
    return np.array(points)


def arc_vectors() -> dict[str, Any]:
    """Golden vectors of the arc fitter (``circlecut.arcs.fit``): polylines, with or without tangents."""
    t = np.linspace(0, 2 * np.pi, 13)[:-1]
    wave_x = np.linspace(0, 6, 120)
    irregular = np.array([0.1, 0.3, 0.35, 0.9, 1.4, 2.0])
    level = circlecut.subdivide(E.QUADRILATERAL, "lian4", 5)
    at, along = _native.touch_points(level, True, True)
    inputs = [
        ("circle, 12 points", np.c_[3 + 2 * np.cos(t), -1 + 2 * np.sin(t)], True, 1e-9, None),
        ("open arc, irregular samples", np.c_[np.cos(irregular), np.sin(irregular)], False, 1e-9, None),
        ("wave, open", np.c_[wave_x, np.sin(wave_x) + 0.2 * np.cos(3 * wave_x)], False, 1e-3, None),
        ("square: four points of one circle", SQUARE, True, 1e-6, None),
        (
            "chaikin non-convex pentagon, 4 levels",
            circlecut.subdivide(NONCONVEX_PENTAGON, "chaikin", 4),
            True,
            1e-3,
            None,
        ),
        ("lian4 quadrilateral, touch points of level 5", at, True, 1e-4, along),
        ("repeated points", np.array([[0, 0], [0, 0], [1, 0], [1, 0], [2, 1], [2, 1]], dtype=float), False, 1e-3, None),
        ("rounded rectangle 40 by 20, corners of radius 5, sampled densely", _rounded_rectangle(), True, 0.1, None),
    ]
    cases = []
    for name, points, closed, tolerance, tangents in inputs:
        pieces = circlecut.arcs.fit(points, tolerance, closed=closed, tangents=tangents).pieces
        cases.append(
            {
                "name": name,
                "points": points.tolist(),
                "closed": closed,
                "tolerance": tolerance,
                "tangents": None if tangents is None else tangents.tolist(),
                "pieces": _pieces(pieces),
            }
        )
    return {
        "generator": "tools/make_vectors.py",
        "about": "circlecut.arcs.fit: per piece x0, y0, x1, y1, cx, cy, sweep (a segment: centre null, sweep 0)",
        "cases": cases,
    }


def package_json(text: str) -> str:
    """web/package.json with the crate's version."""
    return re.sub(r'"version": "[^"]*"', f'"version": "{circlecut.__version__}"', text, count=1)


def inkscape_inx() -> str:
    """The Inkscape extension's dialog (hosts/inkscape/circlecut_smooth.inx): every scheme of the
    registry, by name and summary."""
    from xml.sax.saxutils import escape

    options = "\n".join(
        f'            <option value="{info["name"]}">{escape(info["name"])}: {escape(info["summary"])}</option>'
        for info in sorted(circlecut.schemes(), key=lambda info: info["name"] != "lian4")  # lian4 first: the default
    )
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<!-- Written by tools/make_vectors.py from the registry (make vectors): do not edit by hand. -->
<inkscape-extension xmlns="http://www.inkscape.org/namespace/inkscape/extension">
    <name>Smooth (circlecut)</name>
    <id>org.circlecut.smooth</id>
    <param name="scheme" type="optiongroup" appearance="combo" gui-text="Scheme:">
{options}
    </param>
    <param name="levels" type="int" min="0" max="10" gui-text="Levels:">4</param>
    <param name="tolerance" type="float" min="0" max="1000" precision="4" gui-text="Tolerance (0: by levels):">0</param>
    <param name="keep_corners" type="float" min="0" max="180" precision="1"
           gui-text="Keep corners of at least (degrees, 0: none):">0</param>
    <param name="arcs" type="bool" gui-text="Arcs (needs a tolerance)">false</param>
    <effect needs-live-preview="true">
        <object-type>path</object-type>
        <effects-menu>
            <submenu name="Modify Path"/>
        </effects-menu>
    </effect>
    <script>
        <command location="inx" interpreter="python">circlecut_smooth.py</command>
    </script>
</inkscape-extension>
"""


def extension_toml(text: str) -> str:
    """crates/circlecut-pg/Cargo.toml with the crate's version (the extension's own workspace cannot
    inherit it): the version PostgreSQL's ALTER EXTENSION sees."""
    return re.sub(r'(?m)^version = "[^"]*"', f'version = "{circlecut.__version__}"', text, count=1)


def _json(data: Any) -> str:
    return json.dumps(data, indent=1, allow_nan=False) + "\n"


def outputs(outdir: str) -> dict[str, str]:
    """Every file this writes, by path, with its text."""
    files = {os.path.join(outdir, f"{info['name']}.json"): _json(vectors_for(info)) for info in circlecut.schemes()}
    files[os.path.join(outdir, "arcs", "fit.json")] = _json(arc_vectors())
    web = os.path.join(ROOT, "web")
    files[os.path.join(web, "src", "registry.ts")] = web_registry()
    files[os.path.join(web, "src", "rules", "index.ts")] = web_rules()
    files[os.path.join(web, "src", "presets.json")] = _json(web_presets())
    package = os.path.join(web, "package.json")
    with open(package, encoding="utf-8") as handle:
        files[package] = package_json(handle.read())
    files[os.path.join(ROOT, "hosts", "inkscape", "circlecut_smooth.inx")] = inkscape_inx()
    extension = os.path.join(ROOT, "crates", "circlecut-pg", "Cargo.toml")
    with open(extension, encoding="utf-8") as handle:
        files[extension] = extension_toml(handle.read())
    return files


def stale(outdir: str) -> list[str]:
    """The files that differ from what ``main`` would write."""
    different = []
    for path, text in outputs(outdir).items():
        try:
            with open(path, encoding="utf-8") as handle:
                current = handle.read()
        except FileNotFoundError:
            current = None
        if current != text:
            different.append(os.path.relpath(path, ROOT))
    return different


def main(argv: list[str]) -> int:
    check = "--check" in argv
    args = [a for a in argv if a != "--check"]
    outdir = args[0] if args else os.path.join(ROOT, "tests", "vectors")
    if check:
        different = stale(outdir)
        for path in different:
            print(f"stale: {path} (run make vectors)")
        return 1 if different else 0
    os.makedirs(outdir, exist_ok=True)
    for path, text in outputs(outdir).items():
        if os.path.exists(path):
            with open(path, encoding="utf-8") as handle:
                if handle.read() == text:
                    continue  # unchanged: left alone (make would rebuild what depends on it)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path + ".tmp", "w", encoding="utf-8") as handle:
            handle.write(text)
        os.replace(path + ".tmp", path)
        print(os.path.relpath(path, ROOT))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
