"""Writes the golden vectors tests/vectors/<scheme>.json from the core, through the Python bindings.

    make vectors        # or: .venv/bin/python tools/make_vectors.py tests/vectors

Every scheme, closed and open, on a few shapes (convex, non-convex, with repeated vertices, an open
spiral, a two-point segment), 3 levels, full precision (the shortest text that reads back to the same
float64). The Rust, Python and TypeScript suites all check these files; regenerate them only when a
rule changes on purpose, and review the diff.
"""

from __future__ import annotations

import json
import os
import sys

import numpy as np

import circlecut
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


def main(outdir: str) -> None:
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
