/** The editor's geometry that is not a scheme's: where a click adds a point, the grid, handle sizes,
 * the comb's scale, the colours of the levels, and lian4's circle at one edge. Pure: no DOM. */
import { Lian4 } from "../rules/lian4.js";
import { cross, dot, lengthSquared, type Point, sub } from "../vec.js";

/** Distance from `p` to the segment `ab`. */
export function segmentDistance(p: Point, a: Point, b: Point): number {
  const d = sub(b, a);
  const dd = lengthSquared(d);
  const t = dd > 0 ? Math.min(1, Math.max(0, dot(sub(p, a), d) / dd)) : 0;
  return Math.hypot(p[0] - a[0] - t * d[0], p[1] - a[1] - t * d[1]);
}

/** Whether segments `ab` and `cd` cross at a point inside both (touching at an end does not count). */
function crossesInside(a: Point, b: Point, c: Point, d: Point): boolean {
  const d1 = cross(sub(b, a), sub(c, a));
  const d2 = cross(sub(b, a), sub(d, a));
  const d3 = cross(sub(d, c), sub(a, c));
  const d4 = cross(sub(d, c), sub(b, c));
  return d1 * d2 < 0 && d3 * d4 < 0;
}

/** Where a click at `at` puts a new point, as the index it takes, like a vector editor's path tool:
 * an open curve grows at its nearer end; a closed one takes the point into the nearest edge whose two
 * new edges cross no other edge (the nearest edge when every choice crosses). */
export function insertionIndex(points: Point[], closed: boolean, at: Point): number {
  const n = points.length;
  if (n < 2) return n;
  if (!closed || n < 3) {
    return Math.hypot(at[0] - points[0][0], at[1] - points[0][1]) < Math.hypot(at[0] - points[n - 1][0], at[1] - points[n - 1][1]) ? 0 : n;
  }
  const order = points
    .map((p, i) => ({ i, distance: segmentDistance(at, p, points[(i + 1) % n]) }))
    .sort((a, b) => a.distance - b.distance);
  for (const { i } of order) {
    const [p, q] = [points[i], points[(i + 1) % n]];
    let clear = true;
    for (let j = 0; j < n && clear; j++) {
      if (j === i) continue;
      const [c, d] = [points[j], points[(j + 1) % n]];
      clear = !crossesInside(p, at, c, d) && !crossesInside(at, q, c, d);
    }
    if (clear) return i + 1;
  }
  return order[0].i + 1;
}

/** A round grid step (1, 2 or 5 times a power of ten) at least `minPixels` apart at `scale` pixels per unit. */
export function gridStep(scale: number, minPixels = 24): number {
  const raw = minPixels / scale;
  const power = 10 ** Math.floor(Math.log10(raw));
  for (const m of [1, 2, 5, 10]) if (m * power >= raw) return m * power;
  return 10 * power;
}

/** `p` on the nearest grid node; the step's own rounding error is removed (0.1 · 3 is 0.3). */
export function snap(p: Point, step: number): Point {
  const digits = Math.max(0, -Math.floor(Math.log10(step)) + 1);
  const round = (v: number) => Number((Math.round(v / step) * step).toFixed(Math.min(digits, 15)));
  return [round(p[0]), round(p[1])];
}

/** Handle radius in pixels: 6 when the points are far apart on screen, down to 2.5 when they crowd, so
 * that the curve stays visible between them (a third of the median edge on screen). */
export function handleRadius(points: Point[], scale: number): number {
  if (points.length < 2) return 6;
  const edges = points.slice(1).map((p, i) => Math.hypot(p[0] - points[i][0], p[1] - points[i][1]) * scale);
  edges.sort((a, b) => a - b);
  return Math.min(6, Math.max(2.5, edges[edges.length >> 1] / 3));
}

/** The `q`-quantile of the magnitudes of `values` (0 when empty): the comb's scale, which one spike cannot crush. */
export function quantileMagnitude(values: number[], q: number): number {
  if (values.length === 0) return 0;
  const sorted = Float64Array.from(values, Math.abs).sort();
  return sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))];
}

/** Colours of the intermediate levels 1…9, each at least 3:1 against the white page (WCAG's contrast
 * for graphics) and none the final curve's blue. */
export const LEVEL_COLOURS = ["#c2410c", "#15803d", "#7e22ce", "#0e7490", "#b91c1c", "#a16207", "#be185d", "#4d7c0f", "#475569"];

/** WCAG 2 contrast ratio of two `#rrggbb` colours. */
export function contrast(a: string, b: string): number {
  const luminance = (hex: string) => {
    const [r, g, bl] = [1, 3, 5].map((i) => {
      const c = Number.parseInt(hex.slice(i, i + 2), 16) / 255;
      return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
    });
    return 0.2126 * r + 0.7152 * g + 0.0722 * bl;
  };
  const [la, lb] = [luminance(a), luminance(b)].sort((x, y) => y - x);
  return (la + 0.05) / (lb + 0.05);
}

/** lian4 at edge `k` of a polygon: the circle tangent to the lines of the edge and of its two
 * neighbours (radius scaled by κ about the foot point, as docs/schemes.md reads κ), and the two points
 * level 1 puts on the edge. `circle` is null where the rule falls back to Chaikin's. */
export interface EdgeCut {
  edge: number;
  circle: { centre: Point; radius: number; foot: Point } | null;
  cuts: [Point, Point];
}

export function lian4Cut(points: Point[], closed: boolean, k: number, kappa = 1, eps = 1e-12): EdgeCut | null {
  const n = points.length;
  if (n < 3 || k < 0 || k >= n || (!closed && (k < 1 || k > n - 3))) return null;
  const at = (i: number) => points[(i + n) % n];
  const [p0, p, q, q1] = [at(k - 1), at(k), at(k + 1), at(k + 2)];
  const rule = new Lian4(kappa, eps);
  const a = rule.vertex(p0, p, q);
  const b = rule.vertex(p, q, q1);
  const out: Point[] = [];
  rule.edgePoints(p, q, a, b, out);
  const cuts: [Point, Point] = [out[0], out[1]];
  const sum = a.halfTan + b.halfTan;
  if (!(a.direction === b.direction && a.direction !== 0 && Number.isFinite(1 / sum))) return { edge: k, circle: null, cuts };
  // The bisectors at P_k and P_{k+1} meet at the centre; its foot F on the edge lies t_k/(t_k+t_{k+1})
  // of the way along, and the radius is |E_k|/(t_k + t_{k+1}) (t = tan of half the turn).
  const d = sub(q, p);
  const length = Math.hypot(d[0], d[1]);
  const foot: Point = [p[0] + (d[0] * a.halfTan) / sum, p[1] + (d[1] * a.halfTan) / sum];
  const radius = length / sum;
  const inward: Point = [(-d[1] / length) * a.direction, (d[0] / length) * a.direction];
  const r = kappa * radius;
  return { edge: k, circle: { centre: [foot[0] + inward[0] * r, foot[1] + inward[1] * r], radius: r, foot }, cuts };
}
