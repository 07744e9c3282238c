"""Writes the small example inputs under examples/ that the README's commands use:

    .venv/bin/python tools/make_examples.py examples

- ``countries.geojson``: a few countries of western Europe from Natural Earth's 1:50m admin-0
  countries (public domain), as the npm package world-atlas 2.0.2 gives them, decoded with
  circlecut's TopoJSON reader (fetched with ``npm pack`` into out/data);
- ``drawing.svg``, ``lines.csv``, ``outline.json``: drawn here.

Run it again only to change what the examples hold; review the diff.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import tarfile
import tempfile

from circlecut import formats

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), ".."))
COUNTRIES = ("Belgium", "Netherlands", "Luxembourg", "France", "Germany", "Switzerland", "Liechtenstein", "Austria")

DRAWING = """<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 200 120" width="400" height="240">
  <title>circlecut example drawing</title>
  <g fill="none" stroke="#1f5fbf" stroke-width="2">
    <polygon id="triangle" points="20,100 70,20 100,100"/>
    <rect id="box" x="115" y="25" width="65" height="45" rx="8"/>
    <path id="wave" d="M110 100 C 130 75, 150 125, 170 100 S 190 80, 195 95"/>
  </g>
  <circle cx="160" cy="47" r="6" fill="#d33"/>
</svg>
"""


def lines_csv() -> str:
    """Two open lines: a zigzag and a spiral."""
    zigzag = [(i * 10.0, 0.0 if i % 2 == 0 else 8.0) for i in range(8)]
    spiral = [(50 + t * math.cos(t), 30 + t * math.sin(t)) for t in (0.6 * k for k in range(1, 22))]
    rows = ["x,y"] + [f"{x:.4f},{y:.4f}" for x, y in zigzag] + [""] + [f"{x:.4f},{y:.4f}" for x, y in spiral]
    return "\n".join(rows) + "\n"


def outline_json() -> str:
    """A closed outline with straight runs and corners, as a curve object."""
    points = [[0, 0], [6, 0], [6, 2], [4, 2], [4, 5], [2, 5], [2, 2], [0, 2]]
    return json.dumps({"points": points, "closed": True, "name": "a plus-like outline"}) + "\n"


def countries() -> str:
    with tempfile.TemporaryDirectory() as work:
        subprocess.run(["npm", "pack", "world-atlas@2.0.2", "--silent", "--pack-destination", work], check=True)
        with tarfile.open(next(os.path.join(work, f) for f in os.listdir(work) if f.endswith(".tgz"))) as archive:
            archive.extractall(work, filter="data")
        with open(os.path.join(work, "package", "countries-50m.json"), encoding="utf-8") as handle:
            topology = json.load(handle)
    topology["objects"] = {"countries": topology["objects"]["countries"]}
    geometries = topology["objects"]["countries"]["geometries"]
    topology["objects"]["countries"]["geometries"] = [
        g for g in geometries if g.get("properties", {}).get("name") in COUNTRIES
    ]
    document = formats.read(json.dumps(topology), "topojson")
    collection = json.loads(formats.convert(document, "geojson", precision=5))
    return json.dumps(collection, separators=(",", ":")) + "\n"


def main(outdir: str) -> None:
    os.makedirs(outdir, exist_ok=True)
    for name, text in (
        ("drawing.svg", DRAWING),
        ("lines.csv", lines_csv()),
        ("outline.json", outline_json()),
        ("countries.geojson", countries()),
    ):
        with open(os.path.join(outdir, name), "w", encoding="utf-8") as handle:
            handle.write(text)
        print(os.path.join(outdir, name))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "examples"))
