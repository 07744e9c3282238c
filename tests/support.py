"""Helpers for the Python tests, written from docs/schemes.md and the paper, independently of circlecut's
own code: reference geometry, reference rules, and the tests' tolerances (all here, one place)."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

import circlecut

#: Edge-to-incircle tangency, relative to the radius, for lian4 (docs/schemes.md §3: ≤ 1e-13 after 12 levels).
TANGENCY = 1e-13
#: Points of one circle staying on it, relative to the radius (docs/schemes.md §4.3, §5: ≤ 1e-13 after 6 levels).
ON_CIRCLE = 1e-13
#: lian4's formula against the literal construction, relative to the quadruple's size.
CONSTRUCTION = 1e-12
#: Golden vectors, relative to the input's largest coordinate (the contract of every port).
GOLDEN = 1e-12
#: Two computations of one curve that differ only in rounding (transformed data, other masks).
ROUNDING = 1e-10

#: The largest tangent jump at a joint of an arc spline (the core merges below this in its frame).
JOINT = 1e-9


def joint_allowance(spline) -> np.ndarray:
    """At each joint of ``spline`` (after piece k), the tangent jump it may show: ``JOINT`` plus
    float64's resolution of a tangent there. An arc's tangent is known to that of its centre against
    its radius, a segment's to that of its ends against its length, each to the rounding of the
    coordinates there or of the curve's extent (the core computes in a frame around the curve): the
    short pieces that round a level's sharp turn (radii down to 1e-7 of the extent) carry tangents
    known to about 1e-8."""
    scale = np.where(spline.is_arc, np.nan_to_num(spline.radii), spline.piece_lengths())
    size = np.maximum(np.abs(spline.starts).max(axis=1), np.ptp(spline.starts, axis=0).max())
    return JOINT + 8 * np.finfo(float).eps * size / np.minimum(scale, np.roll(scale, -1))


#: The registry's schemes, in its order, and the facts the tests need of each (the registry is the one
#: source of them; the golden vectors and the level-size tests hold the rules to these facts).
REGISTRY = {info["name"]: info for info in circlecut.schemes()}
SCHEMES = list(REGISTRY)
LINEAR = [name for name, info in REGISTRY.items() if info["linear"]]
NONLINEAR = [name for name in SCHEMES if name not in LINEAR]
#: Slots attached to each vertex, and points per vertex of a closed level, per scheme.
VERTEX_SLOTS = {name: info["vertex_slots"] for name, info in REGISTRY.items()}
ARITY = {name: info["arity"] for name, info in REGISTRY.items()}
#: The circle-average schemes (docs/schemes.md §6), by their default degree m, and the pairs their levels
#: start from for an open polygon of n points (the vertices; or one per edge, with the kept ends).
PAIR_DEGREE = {
    name: next(int(p["default"]) for p in info["params"] if p["name"] == "degree")
    for name, info in REGISTRY.items()
    if any(p["name"] == "degree" for p in info["params"])
}
PAIR_START = {
    "circle_spline": lambda n, keep_ends: n,
    "incircle_spline": lambda n, keep_ends: n + 1 if keep_ends else n - 1,
}


def cross(u, v):
    """z of the cross product of 2D vectors (or rows of them)."""
    u, v = np.asarray(u), np.asarray(v)
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def regular(n: int, radius: float = 1.0, phase: float = 0.0, step: int = 1, centre=(0.0, 0.0)) -> np.ndarray:
    angles = phase + 2 * np.pi * step * np.arange(n) / n
    return np.asarray(centre) + radius * np.column_stack([np.cos(angles), np.sin(angles)])


def tangent_polygon(angles, centre=(0.0, 0.0), radius: float = 1.0) -> np.ndarray:
    """Vertices where the circle's tangents at consecutive ``angles`` meet (line–line intersection)."""
    c = np.asarray(centre, dtype=float)
    pts = []
    for a, b in zip(np.roll(angles, 1), angles):
        # Tangent at angle t: x cos t + y sin t = r (relative to the centre).
        m = np.array([[math.cos(a), math.sin(a)], [math.cos(b), math.sin(b)]])
        pts.append(c + np.linalg.solve(m, [radius, radius]))
    return np.array(pts)


def triangle_incircle(t):
    a, b, c = (np.linalg.norm(t[1] - t[2]), np.linalg.norm(t[2] - t[0]), np.linalg.norm(t[0] - t[1]))
    area = abs(cross(t[1] - t[0], t[2] - t[0])) / 2
    return (a * t[0] + b * t[1] + c * t[2]) / (a + b + c), 2 * area / (a + b + c)


def tangency(points, centre, r, closed=True) -> float:
    p = np.asarray(points)
    q = np.roll(p, -1, 0) if closed else p[1:]
    p = p if closed else p[:-1]
    e, d = q - p, np.asarray(centre) - p
    dist = np.abs(e[:, 0] * d[:, 1] - e[:, 1] * d[:, 0]) / np.linalg.norm(e, axis=1)
    return float(np.max(np.abs(dist - r)) / r)


def turn_sines(p, closed=True):
    p = np.asarray(p, dtype=float)
    if closed:
        u, v = p - np.roll(p, 1, 0), np.roll(p, -1, 0) - p
    else:
        u, v = p[1:-1] - p[:-2], p[2:] - p[1:-1]
    ll = np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1)
    cr = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
    return np.where(ll > 0, cr / np.where(ll > 0, ll, 1), 0.0)


def lian4_weights_paper(prev, p, q, nxt):
    """(ω₁, ω₂) of edge p→q from the paper's eq. (29) with trigonometry, or None where the contract's
    fallback applies."""

    def angle(a, b, c):
        u, v = b - a, c - b
        return math.atan2(abs(float(cross(u, v))), float(np.dot(u, v))), float(cross(u, v)) / (
            np.linalg.norm(u) * np.linalg.norm(v) or 1
        )

    (t1, s1), (t2, s2) = angle(prev, p, q), angle(p, q, nxt)
    if not (s1 * s2 > 0 and abs(s1) > 1e-12 and abs(s2) > 1e-12):
        return None
    alpha1, alpha2 = math.pi - t1, math.pi - t2
    den = math.tan((math.pi - alpha1) / 2) + math.tan((math.pi - alpha2) / 2)
    w1 = math.tan((math.pi - alpha1) / 4) / (math.cos((math.pi - alpha1) / 2) * den)
    w2 = math.tan((math.pi - alpha2) / 4) / (math.cos((math.pi - alpha2) / 2) * den)
    return w1, w2


def literal_construction(prev, p, q, nxt):
    """The paper's steps 1–3 done literally, in extended precision: angle bisectors at p and q meet at
    c; the tangent of the circle about c (radius = its distance to line pq) perpendicular to c→p,
    resp. c→q, crosses pq at the new points."""
    prev, p, q, nxt = (np.asarray(x, dtype=np.longdouble) for x in (prev, p, q, nxt))

    def unit(v):
        return v / np.sqrt(np.sum(v * v))

    def meet(a, da, b, db):
        m = np.array([[da[0], -db[0]], [da[1], -db[1]]], dtype=np.longdouble)
        rhs = b - a
        det = m[0, 0] * m[1, 1] - m[0, 1] * m[1, 0]
        s = (rhs[0] * m[1, 1] - m[0, 1] * rhs[1]) / det
        return a + s * da

    c = meet(p, unit(prev - p) + unit(q - p), q, unit(p - q) + unit(nxt - q))
    e = q - p
    r = abs(e[0] * (c - p)[1] - e[1] * (c - p)[0]) / np.sqrt(np.sum(e * e))

    def cut(a, direction):
        n = unit(a - c)  # tangent line: (x − c)·n = r
        s = (r - np.sum((a - c) * n)) / np.sum(direction * n)
        return a + s * direction

    return cut(p, e).astype(float), cut(q, -e).astype(float)


def registry_masks(name: str) -> tuple[int, list[dict[int, float]]]:
    """A linear scheme's masks as its registry entry gives them, at its parameters' defaults:
    (vertex slots, [slot masks as {offset: weight}]); a weight is ``a + b·w`` for its parameter ``w``."""
    info = REGISTRY[name]
    w = info["params"][0]["default"] if info["params"] else 0.0
    return info["vertex_slots"], [{int(o): a + b * w for o, a, b in slot} for slot in info["masks"]]


def doc_masks() -> dict[str, tuple[int, list[dict[int, float]]]]:
    """The linear masks as docs/schemes.md §2's table writes them, parsed from its formulas
    (``3/16 P_{k−1} + 5/8 P_k``, ``−w(P_{k−1} + P_{k+2}) + (½ + w)(P_k + P_{k+1})``, …), with each
    parameter at the default the row states: the contract, read independently of the code."""
    text = (Path(__file__).parents[1] / "docs" / "schemes.md").read_text()
    section = text.split("## 2. Linear schemes")[1].split("\n## ")[0]
    out = {}
    for row in re.findall(r"^\| `(\w+)` (.*)$", section, re.M):
        name, rest = row
        cells = [c.strip() for c in rest.split("|")]
        # cells: name's tail (equations, parameter and its default), vertex slot, edge slots, limit
        default = re.search(r"tension `(\w)`, default (\d+)/(\d+)", cells[0])
        params = {default[1]: int(default[2]) / int(default[3])} if default else {}
        vertex = [] if cells[1] == "none" else re.findall(r"`([^`]+)`", cells[1])
        edges = re.findall(r"`([^`]+)`", cells[2])
        out[name] = (len(vertex), [_linear_form(f, params) for f in vertex + edges])
    return out


_FRACTIONS = {"¼": 0.25, "½": 0.5, "¾": 0.75}
_TOKEN = re.compile(r"\s*(\d+/\d+|\d+|[¼½¾]|[a-z]|P_k|P_\{k[−+]\d\}|[()+−])")


def _linear_form(formula: str, params: dict[str, float]) -> dict[int, float]:
    """``formula``, a weighted sum of ``P_{k+o}``, as {o: weight} (a scalar is the key None)."""
    tokens = _TOKEN.findall(formula)
    assert "".join(tokens) == formula.replace(" ", ""), f"unparsed: {formula!r}"
    at = 0

    def peek() -> str | None:
        return tokens[at] if at < len(tokens) else None

    def take() -> str:
        nonlocal at
        at += 1
        return tokens[at - 1]

    def add(a: dict, b: dict, sign: float = 1.0) -> dict:
        return {k: a.get(k, 0.0) + sign * b.get(k, 0.0) for k in a.keys() | b.keys()}

    def times(a: dict, b: dict) -> dict:
        scalar, other = (a, b) if set(a) == {None} else (b, a)
        assert set(scalar) == {None}, f"a product of two points in {formula!r}"
        return {k: scalar[None] * v for k, v in other.items()}

    def factor() -> dict:
        token = take()
        if token == "(":
            inner = expression()
            assert take() == ")"
            return inner
        if token == "P_k":
            return {0: 1.0}
        if token.startswith("P_{"):
            return {int(token[4:-1].replace("−", "-")): 1.0}
        if token in _FRACTIONS:
            return {None: _FRACTIONS[token]}
        if token in params:
            return {None: params[token]}
        numerator, _, denominator = token.partition("/")
        return {None: int(numerator) / int(denominator or 1)}

    def term() -> dict:
        sign = 1.0
        if peek() == "−":
            take()
            sign = -1.0
        value = factor()
        while peek() not in (None, "+", "−", ")"):
            value = times(value, factor())
        return {k: sign * v for k, v in value.items()}

    def expression() -> dict:
        value = term()
        while peek() in ("+", "−"):
            sign = -1.0 if take() == "−" else 1.0
            value = add(value, term(), sign)
        return value

    form = expression()
    assert at == len(tokens) and None not in form, f"not a weighted sum of points: {formula!r}"
    return form


def convolve(points, vertex_slots, masks, closed=True, keep_ends=True):
    """One level of a linear scheme by direct mask convolution (docs/schemes.md §1, §2, §7)."""
    p = np.asarray(points, dtype=float)
    n = len(p)
    if closed:

        def at(i):
            return p[i % n]

        rows = [sum(w * at(k + o) for o, w in m.items()) for k in range(n) for m in masks]
        return np.array(rows)
    reach = max(abs(o) for m in masks for o in m) + 1

    def at(i):  # straight continuation beyond the ends
        if i < 0:
            return p[0] + (-i) * (p[0] - p[1])
        if i >= n:
            return p[-1] + (i - n + 1) * (p[-1] - p[-2])
        return p[i]

    assert reach < n + 8
    rows = [sum(w * at(k + o) for o, w in m.items()) for k in range(n - 1) for m in masks]
    rows += [sum(w * at(n - 1 + o) for o, w in m.items()) for m in masks[:vertex_slots]]
    out = np.array(rows)
    if keep_ends and vertex_slots == 0:
        out = np.vstack([p[:1], out, p[-1:]])
    return out


def writing(command: list[str], folder, seconds: float = 60, **popen):
    """The command started, once it has made a temporary file or staging folder in ``folder`` (so that
    it is caught mid-write); the test fails if it ends or takes ``seconds`` before that."""
    import os
    import subprocess
    import time

    import pytest

    from circlecut.formats.files import TEMP_PREFIX

    process = subprocess.Popen(command, stderr=subprocess.PIPE, text=True, **popen)
    deadline = time.monotonic() + seconds
    while not [n for n in os.listdir(folder) if n.startswith(TEMP_PREFIX)]:
        if process.poll() is not None or time.monotonic() > deadline:
            pytest.fail(f"the write finished before it could be stopped: {process.stderr.read()}")
        time.sleep(0.002)
    return process


def slow_midpoints(prev, p, q, following, seconds=0.2):
    """A Python rule (midpoints, with the vertices kept) that takes ``seconds`` per call: a run on a
    cluster that lasts long enough to be interrupted. Defined here, at module level, so that worker
    processes unpickle it."""
    import time

    time.sleep(seconds)
    return np.stack([p, (p + q) / 2], 1)


def wkt_arcs(line):
    """Every arc a WKT geometry writes, as (its two ends either way, its midpoint), in its numbers."""
    found = set()
    for run in re.findall(r"CIRCULARSTRING\(([^()]*)\)", line):
        points = [p.strip() for p in run.split(",")]
        found |= {(frozenset([points[k], points[k + 2]]), points[k + 1]) for k in range(0, len(points) - 2, 2)}
    return found
