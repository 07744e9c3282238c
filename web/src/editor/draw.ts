/** What the editor draws, as SVG markup from a drawing and a view: pure functions, so that the page
 * and the exported file draw the same thing. */
import { fitArcs, type Piece, radius, touchPoints } from "../arcs.js";
import { curvature, incircle, levelSizes, type Point, Scheme, subdivide, subdivideLevels } from "../index.js";
import type { Drawing } from "./state.js";

export interface Layers {
  control: boolean;
  levels: boolean;
  curve: boolean;
  vertices: boolean;
  comb: boolean;
  incircle: boolean;
  arcs: boolean;
}

export const DEFAULT_LAYERS: Layers = {
  control: true,
  levels: false,
  curve: true,
  vertices: false,
  comb: false,
  incircle: true,
  arcs: false,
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

/** Paths are written in tenths of a pixel as whole numbers (inside a group scaled by 1/10): the curve
 * of 20 points at 8 levels has 5,120 points and is redrawn on every move, and whole numbers are the
 * cheapest to print and to parse. */
const UNIT = 10;
const MAX_TEETH = 1024;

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

/** The layers below the handles, as SVG markup. */
export function drawingMarkup(d: Drawing, result: Result, layers: Layers, view: View): string {
  const parts: string[] = [];
  const final = result.final;
  if (layers.incircle && d.closed) {
    const circle = incircle(d.points);
    if (circle) {
      const [cx, cy] = toScreen(view, circle.centre);
      const at = (v: number) => Math.round(v * UNIT);
      parts.push(`<circle class="incircle" data-layer="incircle" cx="${at(cx)}" cy="${at(cy)}" r="${at(circle.radius * view.scale)}"/>`);
    }
  }
  if (layers.levels && result.levels.length > d.levels) {
    for (let l = 1; l < d.levels; l++) {
      parts.push(`<path class="level" data-layer="levels" data-level="${l}" d="${pathData(result.levels[l], d.closed, view)}"/>`);
    }
  }
  if (layers.control) {
    parts.push(`<path class="control" data-layer="control" d="${pathData(d.points, d.closed, view)}"/>`);
  }
  if (layers.comb && final.length > 2) {
    const { kappa, normal } = curvature(final, d.closed);
    const largest = Math.max(...kappa.map(Math.abs), 1e-300);
    const reach = (0.12 * Math.min(view.width, view.height)) / view.scale / largest;
    const k = view.scale * UNIT;
    const ox = (view.width / 2) * UNIT - view.centre[0] * k;
    const oy = (view.height / 2) * UNIT + view.centre[1] * k;
    // At most MAX_TEETH teeth: more are closer together than a pixel, and cost a redraw its frame.
    const stride = Math.ceil(final.length / MAX_TEETH);
    let teeth = "";
    for (let i = 0; i < final.length; i += stride) {
      const p = final[i];
      const [x, y] = [ox + p[0] * k, oy - p[1] * k];
      const [dx, dy] = [-normal[i][0] * kappa[i] * reach * k, normal[i][1] * kappa[i] * reach * k];
      teeth += `M${Math.round(x)},${Math.round(y)}l${Math.round(dx)},${Math.round(dy)}`;
    }
    parts.push(`<path class="comb" data-layer="comb" d="${teeth}"/>`);
  }
  if (layers.curve && final.length > 0) {
    parts.push(`<path class="curve" data-layer="curve" d="${pathData(final, d.closed, view)}"/>`);
  }
  if (layers.arcs && final.length > 0) {
    const pieces = curveArcs(d, final);
    const arcs = pieces.filter((p) => p.kind === "arc").length;
    parts.push(
      `<path class="arcs" data-layer="arcs" data-arcs="${arcs}" data-segments="${pieces.length - arcs}" d="${arcPathData(pieces, d.closed, view)}"/>`,
    );
  }
  if (layers.vertices && final.length > 0) {
    // Each vertex a dot: a zero-length segment with a round cap.
    const dots = `${pathData(final, false, view).replace(/L/g, "l0,0M")}l0,0`;
    parts.push(`<path class="curve-vertex" data-layer="vertices" d="${dots}"/>`);
  }
  return `<g transform="scale(${1 / UNIT})">${parts.join("")}</g>`;
}

/** A standalone SVG file of the drawing, fitted to its own viewBox, in world coordinates mirrored to SVG's y-down. */
export function exportSvg(d: Drawing, result: Result, layers: Layers): string {
  const every = [...d.points, ...result.final];
  const view = fitView(every, 800, 800);
  const body = drawingMarkup(d, result, { ...layers, levels: false, vertices: false }, view);
  const style =
    ".control{fill:none;stroke:#8a93a3;stroke-width:1.2;stroke-dasharray:5 4}.curve{fill:none;stroke:#1f5fbf;stroke-width:2.2;stroke-linejoin:round}.comb{fill:none;stroke:#d9822b;stroke-width:.8}.incircle{fill:none;stroke:#c2185b;stroke-width:1.2;stroke-dasharray:3 3}.arcs{fill:none;stroke:#2e8b57;stroke-width:1.6}path,circle{vector-effect:non-scaling-stroke}";
  return `<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 800 800" width="800" height="800"><title>circlecut ${d.scheme}, ${d.levels} levels</title><style>${style}</style><rect width="800" height="800" fill="white"/>${body}</svg>\n`;
}

/** The CLI's JSON curve object, with the control polygon and the settings as extra members (which the
 * CLI keeps and the editor reads back). */
export function exportJson(d: Drawing, result: Result): string {
  const points = result.error === null ? result.final : d.points;
  return `${JSON.stringify({ points, closed: d.closed, control: d.points, scheme: d.scheme, params: d.params, levels: d.levels })}\n`;
}
