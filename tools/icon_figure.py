"""Draws docs/icons.png: a dozen bootstrap-icons (1.13.2, fetched from npm into out/data) as read, and
smoothed by lian4 at 3 levels with corners of 60° kept and with none kept.

    .venv/bin/python tools/icon_figure.py docs/icons.png

Needs matplotlib (circlecut[plot]).
"""

from __future__ import annotations

import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import circlecut
from circlecut import formats

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests"))
import realdata

ICONS = [
    "heart",
    "gear",
    "star",
    "house",
    "cloud",
    "bell",
    "chat",
    "award",
    "bookmark",
    "lightning",
    "envelope-paper-fill",
    "file-earmark",
]
ROWS = [("as read", {}), ("corners ≥ 60°\nkept", {"keep_corners": 60}), ("no corner\nkept", {})]


def curves(name: str, settings: dict | None) -> list[np.ndarray]:
    text = (realdata.package("bootstrap-icons") / "icons" / f"{name}.svg").read_text()
    document = formats.read(text, "svg")
    if settings is not None:
        circlecut.smooth(document, "lian4", 3, **settings)
    return [np.vstack([c.points, c.points[:1]]) if c.closed else np.asarray(c.points) for c in document.curves]


def main(output: str) -> None:
    fig, axes = plt.subplots(len(ROWS), len(ICONS), figsize=(len(ICONS) * 1.3, len(ROWS) * 1.5))
    for row, (title, settings) in enumerate(ROWS):
        for column, name in enumerate(ICONS):
            ax = axes[row][column]
            for points in curves(name, None if row == 0 else settings):
                ax.plot(points[:, 0], points[:, 1], lw=0.8, color="#1f5fbf" if row else "#333")
            ax.set_xlim(-0.5, 16.5)
            ax.set_ylim(16.5, -0.5)
            ax.set_aspect(1)
            ax.axis("off")
            if row == 0:
                ax.set_title(name, fontsize=6)
        axes[row][0].text(-2, 8, title, fontsize=7, va="center", ha="right")
    fig.suptitle("bootstrap-icons read by circlecut, and smoothed by lian4 at 3 levels", fontsize=8)
    fig.tight_layout()
    fig.savefig(output + ".tmp.png", dpi=110)
    os.replace(output + ".tmp.png", output)
    print(output)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "docs/icons.png")
