"""Writes the golden vectors tests/vectors/<scheme>.json from the core, through the Python bindings.

    make vectors        # or: .venv/bin/python tools/make_vectors.py tests/vectors

Every scheme, closed and open, on a few shapes (convex, non-convex, with repeated vertices, an open
spiral, a two-point segment), 3 levels, full precision (the shortest text that reads back to the same
float64); and web/src/registry.json and web/src/presets.json, the registry, tolerances and the paper's
shapes for the TypeScript port and the editor. The Rust, Python and TypeScript suites all check these
files; regenerate them only when a rule changes on purpose, and review the diff.
"""

from __future__ import annotations

import json
import os
import sys

import numpy as np

import circlecut
import circlecut.examples as E
from circlecut.examples import NONCONVEX_PENTAGON, SCALENE_TRIANGLE, SPIRAL_OPEN, SQUARE, T_SHAPE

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
VARIANTS = {"lian4": [{"kappa": 0.5}, {"kappa": 1.1}], "dlg4": [{"w": 0.1}], "lian3": [{"w": 0.25}],
            "lian3b": [{"w": 0.3}]}


def vectors_for(info: dict) -> dict:
    cases = []
    for params in [{}] + VARIANTS.get(info["name"], []):
        chosen = circlecut.scheme(info["name"], **params)
        for name, points, closed, keep_ends in CASES:
            out = chosen.subdivide(points, LEVELS, closed=closed, keep_ends=keep_ends)
            suffix = "".join(f"_{k}_{v:g}" for k, v in params.items())
            cases.append({"name": name + suffix, "closed": closed, "keep_ends": keep_ends, "levels": LEVELS,
                          "params": params, "input": points.tolist(), "output": out.tolist()})
    defaults = {p["name"]: p["default"] for p in info["params"]}
    return {"scheme": info["name"], "defaults": defaults, "version": circlecut.__version__,
            "generator": "tools/make_vectors.py", "cases": cases}


#: The registry and tolerances as the web port reads them (one source: the core's registry).
WEB_REGISTRY = os.path.join(os.path.dirname(__file__), "..", "web", "src", "registry.json")


#: The editor's presets: the paper's shapes, from circlecut.examples (one source for every language).
WEB_PRESETS = os.path.join(os.path.dirname(__file__), "..", "web", "src", "presets.json")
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


def web_registry() -> dict:
    return {"generator": "tools/make_vectors.py", "version": circlecut.__version__,
            "tolerances": circlecut.TOLERANCES, "schemes": circlecut.schemes()}


def web_presets() -> dict:
    return {"generator": "tools/make_vectors.py",
            "presets": [{"name": name, "label": label, "points": points.tolist(), "closed": closed}
                        for name, label, points, closed in PRESETS]}


def _write_json(path: str, data: dict) -> None:
    with open(path + ".tmp", "w", encoding="utf-8") as handle:
        json.dump(data, handle, indent=1, allow_nan=False)
        handle.write("\n")
    os.replace(path + ".tmp", path)
    print(os.path.normpath(path))


def main(outdir: str) -> None:
    _write_json(WEB_REGISTRY, web_registry())
    _write_json(WEB_PRESETS, web_presets())
    os.makedirs(outdir, exist_ok=True)
    for info in circlecut.schemes():
        path = os.path.join(outdir, f"{info['name']}.json")
        with open(path + ".tmp", "w", encoding="utf-8") as handle:
            json.dump(vectors_for(info), handle, indent=1, allow_nan=False)
            handle.write("\n")
        os.replace(path + ".tmp", path)
        print(path)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "tests/vectors")
