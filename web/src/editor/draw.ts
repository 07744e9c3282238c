/** What the editor draws from a drawing and a view: the dense layers on a canvas, the light ones as
 * SVG above it, the handles above both (main.ts). */
import { fitArcs, type Piece, radius, touchPoints } from "../arcs.js";
import { curvature, incircle, levelSizes, type Point, Scheme, subdivide, subdivideLevels } from "../index.js";
import { type EdgeCut, LEVEL_COLOURS, quantileMagnitude } from "./geometry.js";
import type { Drawing } from "./state.js";

export interface Layers {
  control: boolean;
  levels: boolean;
  curve: boolean;
  vertices: boolean;
  comb: boolean;
  incircle: boolean;
  arcs: boolean;
  /** lian4's circle and cuts at the selected point's edge. */
  cut: boolean;
  grid: boolean;
}

export const DEFAULT_LAYERS: Layers = {
  control: true,
  levels: false,
  curve: true,
  vertices: false,
  comb: false,
  incircle: true,
  arcs: false,
  cut: true,
  grid: false,
};

/** The arc-spline tolerance: this fraction of the final curve's diagonal (docs/arcs.md). */
export const ARC_TOLERANCE = 1e-3;

/** The final curve as an arc spline within ARC_TOLERANCE of its size: for lian4 through the touch points
 * of its edges (where a polygon's incircle touches, exactly), else through its points. */
export function curveArcs(d: Drawing, final: Point[]): Piece[] {
  if (final.length < (d.closed ? 3 : 2)) return [];
  let [lx, ly, hx, hy] = [Number.POSITIVE_INFINITY, Number.POSITIVE_INFINITY, Number.NEGATIVE_INFINITY, Number.NEGATIVE_INFINITY];
  for (const [x, y] of final) [lx, ly, hx, hy] = [Math.min(lx, x), Math.min(ly, y), Math.max(hx, x), Math.max(hy, y)];
  const tolerance = ARC_TOLERANCE * Math.max(Math.hypot(hx - lx, hy - ly), 1e-300);
  if (d.scheme === "lian4" && d.levels > 0) {
    const { at, along } = touchPoints(final, d.closed, true);
    return fitArcs(at, tolerance, d.closed, along);
  }
  return fitArcs(final, tolerance, d.closed);
}

/** An arc spline on screen: y is mirrored, so every sweep flag is reversed. */
function arcPathData(pieces: Piece[], closed: boolean, view: View): string {
  if (pieces.length === 0) return "";
  const k = view.scale * UNIT;
  const ox = (view.width / 2) * UNIT - view.centre[0] * k;
  const oy = (view.height / 2) * UNIT + view.centre[1] * k;
  const at = (p: Point) => `${Math.round(ox + p[0] * k)},${Math.round(oy - p[1] * k)}`;
  let d = `M${at(pieces[0].start)}`;
  for (const p of pieces) {
    if (p.kind === "line") d += `L${at(p.end)}`;
    else {
      const r = Math.round(radius(p) * k);
      d += `A${r},${r} 0 ${Math.abs(p.sweep) > Math.PI ? 1 : 0} ${p.sweep > 0 ? 0 : 1} ${at(p.end)}`;
    }
  }
  return closed ? `${d}Z` : d;
}

/** World (y up) to screen pixels (y down): `scale` pixels per unit about `centre`. */
export interface View {
  centre: Point;
  scale: number;
  width: number;
  height: number;
}

export const toScreen = (v: View, p: Point): Point => [
  v.width / 2 + (p[0] - v.centre[0]) * v.scale,
  v.height / 2 - (p[1] - v.centre[1]) * v.scale,
];
export const toWorld = (v: View, s: Point): Point => [
  v.centre[0] + (s[0] - v.width / 2) / v.scale,
  v.centre[1] - (s[1] - v.height / 2) / v.scale,
];

/** The view that shows these points with a margin. */
export function fitView(points: Point[], width: number, height: number): View {
  if (points.length === 0) return { centre: [0, 0], scale: Math.min(width, height) / 10, width, height };
  const xs = points.map((p) => p[0]);
  const ys = points.map((p) => p[1]);
  const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
  const span = Math.max(x1 - x0, y1 - y0, 1e-9);
  return { centre: [(x0 + x1) / 2, (y0 + y1) / 2], scale: (0.8 * Math.min(width, height)) / span, width, height };
}

/** The curves of a drawing: the final one, and (when asked) every level before it (level 0 is the
 * control polygon); or the error that keeps the scheme from running (too few points, say). */
export interface Result {
  final: Point[];
  levels: Point[][];
  error: string | null;
  count: number | null;
}

export function compute(d: Drawing, withLevels: boolean): Result {
  try {
    const scheme = Scheme.named(d.scheme, d.params);
    const options = { closed: d.closed };
    const count = levelSizes(scheme, d.points.length, d.levels, options)[d.levels];
    if (withLevels) {
      const levels = subdivideLevels(d.points, scheme, d.levels, options);
      return { final: levels[d.levels], levels, error: null, count };
    }
    return { final: subdivide(d.points, scheme, d.levels, options), levels: [d.points], error: null, count };
  } catch (error) {
    return { final: [], levels: [d.points], error: (error as Error).message, count: null };
  }
}

/** Overlay paths are written in tenths of a pixel as whole numbers (inside a group scaled by 1/10):
 * whole numbers are the cheapest to print and to parse. */
const UNIT = 10;

function pathData(points: Point[], closed: boolean, view: View): string {
  if (points.length === 0) return "";
  const k = view.scale * UNIT;
  const ox = (view.width / 2) * UNIT - view.centre[0] * k;
  const oy = (view.height / 2) * UNIT + view.centre[1] * k;
  let d = "M";
  for (let i = 0; i < points.length; i++) {
    const p = points[i];
    d += `${(i ? "L" : "") + Math.round(ox + p[0] * k)},${Math.round(oy - p[1] * k)}`;
  }
  return closed && points.length > 2 ? `${d}Z` : d;
}

/** The light layers, drawn as SVG above the canvas: the incircle, the control polygon, the arcs, and
 * lian4's circle and cuts at the selected edge. */
export function overlayMarkup(d: Drawing, result: Result, layers: Layers, view: View, cut: EdgeCut | null): string {
  const parts: string[] = [];
  const at = (v: number) => Math.round(v * UNIT);
  const circleAt = (className: string, layer: string, centre: Point, r: number) => {
    const [cx, cy] = toScreen(view, centre);
    return `<circle class="${className}" data-layer="${layer}" cx="${at(cx)}" cy="${at(cy)}" r="${at(r * view.scale)}"/>`;
  };
  if (layers.incircle && d.closed) {
    const circle = incircle(d.points);
    if (circle) parts.push(circleAt("incircle", "incircle", circle.centre, circle.radius));
  }
  if (layers.control) {
    parts.push(`<path class="control" data-layer="control" d="${pathData(d.points, d.closed, view)}"/>`);
  }
  if (layers.arcs && result.final.length > 0) {
    const pieces = curveArcs(d, result.final);
    const arcs = pieces.filter((p) => p.kind === "arc").length;
    parts.push(
      `<path class="arcs" data-layer="arcs" data-arcs="${arcs}" data-segments="${pieces.length - arcs}" d="${arcPathData(pieces, d.closed, view)}"/>`,
    );
  }
  if (cut) {
    if (cut.circle) parts.push(circleAt("cut-circle", "cut", cut.circle.centre, cut.circle.radius));
    for (const [i, p] of cut.cuts.entries()) {
      const [x, y] = toScreen(view, p);
      parts.push(`<circle class="cut-point" data-layer="cut" data-cut="${i}" cx="${at(x)}" cy="${at(y)}" r="${at(4)}"/>`);
    }
  }
  return `<g transform="scale(${1 / UNIT})">${parts.join("")}</g>`;
}

/** How the dense layers are painted: the comb's length factor, the grid's step (0: no grid). */
export interface Paint {
  combScale: number;
  gridStep: number;
}

/** At most this many comb teeth: more are closer together than a pixel. */
const MAX_TEETH = 2048;

/** The dense layers (grid, intermediate levels, the curve, its vertices, the comb) painted on a 2-D
 * canvas, in CSS pixels: a curve of 51,200 points is one path, not 51,200 SVG path commands parsed on
 * every move. Returns what it painted, for the tests. */
export function paintCanvas(
  g: CanvasRenderingContext2D,
  d: Drawing,
  result: Result,
  layers: Layers,
  view: View,
  paint: Paint,
): Record<string, number> {
  const painted: Record<string, number> = {};
  g.fillStyle = "#ffffff";
  g.fillRect(0, 0, view.width, view.height);
  const k = view.scale;
  const ox = view.width / 2 - view.centre[0] * k;
  const oy = view.height / 2 + view.centre[1] * k;
  const trace = (points: Point[], closed: boolean) => {
    g.beginPath();
    for (let i = 0; i < points.length; i++) {
      const p = points[i];
      if (i) g.lineTo(ox + p[0] * k, oy - p[1] * k);
      else g.moveTo(ox + p[0] * k, oy - p[1] * k);
    }
    if (closed && points.length > 2) g.closePath();
  };
  if (paint.gridStep > 0) {
    const step = paint.gridStep;
    const [left, top] = toWorld(view, [0, 0]);
    const [right, bottom] = toWorld(view, [view.width, view.height]);
    g.beginPath();
    let lines = 0;
    for (let x = Math.ceil(left / step) * step; x <= right; x += step, lines++) {
      g.moveTo(Math.round(ox + x * k) + 0.5, 0);
      g.lineTo(Math.round(ox + x * k) + 0.5, view.height);
    }
    for (let y = Math.ceil(bottom / step) * step; y <= top; y += step, lines++) {
      g.moveTo(0, Math.round(oy - y * k) + 0.5);
      g.lineTo(view.width, Math.round(oy - y * k) + 0.5);
    }
    g.strokeStyle = "#e3e7ee";
    g.lineWidth = 1;
    g.setLineDash([]);
    g.stroke();
    painted.grid = lines;
  }
  const final = result.final;
  if (layers.levels && result.levels.length > d.levels) {
    g.lineWidth = 1.2;
    for (let l = 1; l < d.levels; l++) {
      trace(result.levels[l], d.closed);
      g.strokeStyle = LEVEL_COLOURS[(l - 1) % LEVEL_COLOURS.length];
      g.stroke();
    }
    painted.levels = Math.max(0, d.levels - 1);
  }
  if (layers.comb && final.length > 2) {
    const stride = Math.ceil(final.length / MAX_TEETH);
    const { kappa, normal } = curvature(final, d.closed, stride);
    // A robust scale: the 95th percentile of |κ| reaches 8% of the canvas, so one spike cannot crush
    // the rest; teeth past three times that are cut at it.
    const typical = Math.max(quantileMagnitude(kappa, 0.95), 1e-300);
    const reach = (paint.combScale * 0.08 * Math.min(view.width, view.height)) / typical;
    const longest = 3 * paint.combScale * 0.08 * Math.min(view.width, view.height);
    g.beginPath();
    let teeth = 0;
    for (let t = 0; t < kappa.length; t++, teeth++) {
      const p = final[t * stride];
      const [x, y] = [ox + p[0] * k, oy - p[1] * k];
      const length = Math.max(-longest, Math.min(longest, kappa[t] * reach));
      g.moveTo(x, y);
      g.lineTo(x - normal[t][0] * length, y + normal[t][1] * length);
    }
    g.strokeStyle = "#d9822b";
    g.lineWidth = 0.8;
    g.stroke();
    painted.comb = teeth;
  }
  if (layers.curve && final.length > 0) {
    trace(final, d.closed);
    g.strokeStyle = "#1f5fbf";
    g.lineWidth = 2.2;
    g.lineJoin = "round";
    g.stroke();
    painted.curve = final.length;
  }
  if (layers.vertices && final.length > 0) {
    g.fillStyle = "#1f5fbf";
    g.beginPath();
    for (const p of final) g.rect(ox + p[0] * k - 1.5, oy - p[1] * k - 1.5, 3, 3);
    g.fill();
    painted.vertices = final.length;
  }
  return painted;
}
