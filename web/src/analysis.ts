/** What the editor draws beside the curve: the incircle of a control polygon that has one, and the
 * discrete curvature of a curve (for its comb). */

import { asBool, asPoints, show } from "./check.js";
import { InputError } from "./errors.js";
import { THRESHOLDS } from "./thresholds.js";
import { cross, length, type Point, sub } from "./vec.js";

export interface Circle {
  centre: Point;
  radius: number;
}

function distanceToLine(c: Point, a: Point, b: Point): number {
  const d = sub(b, a);
  return Math.abs(cross(d, sub(c, a))) / length(d);
}

/** The circle touching every edge of a closed polygon whose vertices all turn the same way, or null:
 * the bisectors at two vertices meet at its centre, and every edge must be at the same distance from
 * it (within INCIRCLE_RESIDUAL of the polygon's size). */
export function incircle(points: Point[]): Circle | null {
  asPoints(points, 0, true);
  const n = points.length;
  if (n < 3) return null;
  let sign = 0;
  for (let i = 0; i < n; i++) {
    const turn = cross(sub(points[i], points[(i + n - 1) % n]), sub(points[(i + 1) % n], points[i]));
    if (turn === 0 || (sign !== 0 && Math.sign(turn) !== sign)) return null;
    sign = Math.sign(turn);
  }
  const bisector = (i: number): [Point, Point] => {
    const p = points[i];
    const u = sub(points[(i + n - 1) % n], p);
    const v = sub(points[(i + 1) % n], p);
    const lu = length(u);
    const lv = length(v);
    return [p, [u[0] / lu + v[0] / lv, u[1] / lu + v[1] / lv]];
  };
  const [p, d] = bisector(0);
  const [q, e] = bisector(1);
  const det = cross(d, e);
  if (Math.abs(det) < 1e-12) return null;
  const t = cross(sub(q, p), e) / det;
  const centre: Point = [p[0] + t * d[0], p[1] + t * d[1]];
  const radius = distanceToLine(centre, points[0], points[1]);
  const size = Math.max(...points.map((r) => length(sub(r, points[0]))));
  for (let i = 0; i < n; i++) {
    if (Math.abs(distanceToLine(centre, points[i], points[(i + 1) % n]) - radius) > THRESHOLDS.INCIRCLE_RESIDUAL * size) return null;
  }
  return { centre, radius };
}

/** Signed curvature at each point from the circle through it and its neighbours (0 at open ends and
 * where two of the three points coincide), with the unit normal it is measured along; with `every`,
 * only at points 0, every, 2·every, … (a comb needs no more teeth than pixels). */
export function curvature(points: Point[], closed: boolean, every = 1): { kappa: number[]; normal: Point[] } {
  asPoints(points, 0, asBool("closed", closed, true));
  if (typeof every !== "number" || !(every >= 1) || !Number.isFinite(every)) {
    throw new InputError(`every must be a number >= 1, got ${show(every)}`);
  }
  const n = points.length;
  const kappa: number[] = [];
  const normal: Point[] = [];
  for (let i = 0; i < n; i += Math.max(1, Math.floor(every))) {
    const a = points[(i + n - 1) % n];
    const b = points[i];
    const c = points[(i + 1) % n];
    const chord = sub(c, a);
    const lc = length(chord);
    if ((!closed && (i === 0 || i === n - 1)) || lc === 0) {
      kappa.push(0);
      normal.push([0, 0]);
      continue;
    }
    const denominator = length(sub(b, a)) * length(sub(c, b)) * lc;
    kappa.push(denominator === 0 ? 0 : (2 * cross(sub(b, a), sub(c, b))) / denominator);
    normal.push([-chord[1] / lc, chord[0] / lc]);
  }
  return { kappa, normal };
}
