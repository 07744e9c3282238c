"""SVG drawings of control polygons and their curves, as plain text (no dependency)."""

from __future__ import annotations

from dataclasses import dataclass, field
from html import escape

import numpy as np


@dataclass
class Layer:
    points: np.ndarray
    closed: bool
    stroke: str = "#1f5fbf"
    width: float = 1.5
    dash: str | None = None
    dots: bool = False


@dataclass
class Panel:
    title: str
    layers: list[Layer] = field(default_factory=list)
    circles: list[tuple[np.ndarray, float]] = field(default_factory=list)


def _fmt(v: float) -> str:
    return f"{v:.3f}".rstrip("0").rstrip(".")


def figure(panels: list[Panel], columns: int = 3, size: int = 260, title: str = "") -> str:
    """Panels on a grid, each scaled to fit its own square, y up."""
    rows = -(-len(panels) // columns)
    head = 28 if title else 0
    width, height = columns * size, rows * (size + 22) + head
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}" font-family="sans-serif">',
        f'<rect width="{width}" height="{height}" fill="white"/>',
    ]
    if title:
        parts.append(f'<text x="{width / 2}" y="19" font-size="16" text-anchor="middle">{escape(title)}</text>')
    for i, panel in enumerate(panels):
        x0, y0 = (i % columns) * size, head + (i // columns) * (size + 22)
        parts.append(_panel(panel, x0, y0, size))
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


def _panel(panel: Panel, x0: float, y0: float, size: float) -> str:
    every = [layer.points for layer in panel.layers] + [np.array([c - r, c + r]) for c, r in panel.circles]
    allp = np.vstack(every)
    lo, hi = allp.min(0), allp.max(0)
    span = max(float((hi - lo).max()), 1e-12)
    scale = (size - 24) / span
    centre = (lo + hi) / 2

    def xy(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return (
            x0 + size / 2 + (p[..., 0] - centre[0]) * scale,
            y0 + 22 + size / 2 - 11 - (p[..., 1] - centre[1]) * scale,
        )

    out = [
        f'<g><text x="{x0 + size / 2}" y="{y0 + 16}" font-size="13" text-anchor="middle">{escape(panel.title)}</text>'
    ]
    for c, r in panel.circles:
        cx, cy = xy(np.asarray(c))
        out.append(
            f'<circle cx="{_fmt(float(cx))}" cy="{_fmt(float(cy))}" r="{_fmt(r * scale)}" fill="none" '
            f'stroke="#d33" stroke-width="0.8" stroke-dasharray="4 3"/>'
        )
    for layer in panel.layers:
        xs, ys = xy(layer.points)
        coords = " ".join(f"{_fmt(a)},{_fmt(b)}" for a, b in zip(xs, ys))
        tag = "polygon" if layer.closed else "polyline"
        dash = f' stroke-dasharray="{layer.dash}"' if layer.dash else ""
        out.append(
            f'<{tag} points="{coords}" fill="none" stroke="{layer.stroke}" '
            f'stroke-width="{layer.width}" stroke-linejoin="round"{dash}/>'
        )
        if layer.dots:
            out.extend(f'<circle cx="{_fmt(a)}" cy="{_fmt(b)}" r="2.2" fill="{layer.stroke}"/>' for a, b in zip(xs, ys))
    out.append("</g>")
    return "\n".join(out)
