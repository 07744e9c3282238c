/** `circle_spline`: Lane–Riesenfeld with circle averages from the vertices, each with the normal of the
 * circle through it and its neighbours (docs/schemes.md §6); the core's rules/circle_spline.rs. */

import type { Pair, PairRule } from "../pairs.js";
import { ZERO_LENGTH } from "../thresholds.js";
import { length, type Point, rightNormal, scale, sub } from "../vec.js";
import type { Params } from "./index.js";

/** The unit tangent at `p` of the circle through `prev, p, next` (the direction of |v|û + |u|v̂). */
export function circleTangent(prev: Point, p: Point, next: Point): Point | null {
  const u = sub(p, prev);
  const v = sub(next, p);
  const lu = length(u);
  const lv = length(v);
  const floor = ZERO_LENGTH;
  if (lu > floor && lv > floor) {
    const a = scale(u, lv / lu);
    const b = scale(v, lu / lv);
    const t: Point = [a[0] + b[0], a[1] + b[1]];
    const lt = length(t);
    return lt > floor * (lu + lv) ? scale(t, 1 / lt) : scale(u, 1 / lu);
  }
  if (lu > floor) return scale(u, 1 / lu);
  if (lv > floor) return scale(v, 1 / lv);
  return null;
}

/** The unit vector along `d` when it is longer than ZERO_LENGTH (closer points count as one, as the core). */
export function unit(d: Point): Point | null {
  const l = length(d);
  return l > ZERO_LENGTH ? scale(d, 1 / l) : null;
}

/** Inside a run of repeated points: the direction the nearest other points give (as the core). */
export function directionOfRun(points: Point[], k: number, closed: boolean): Point | null {
  const n = points.length;
  const here = points[k];
  const other = (p: Point): boolean => unit(sub(p, here)) !== null;
  for (let step = 1; step < n; step++) {
    const bi = closed ? (k + n - (step % n)) % n : k - step;
    const ai = closed ? (k + step) % n : k + step;
    const before = bi >= 0 && other(points[bi]) ? points[bi] : null;
    const after = ai < n && other(points[ai]) ? points[ai] : null;
    if (before && after && unit(sub(after, before))) return unit(sub(after, before));
    if (before) return unit(sub(here, before));
    if (after) return unit(sub(after, here));
  }
  return null;
}

export class CircleSpline implements PairRule {
  readonly kind = "pairs";
  constructor(readonly degree: number) {}

  initialLen(n: number): number {
    return n;
  }

  minPoints(closed: boolean, keepEnds: boolean): number {
    if (closed) return 3;
    return Math.max(2, keepEnds ? this.degree - 1 : this.degree);
  }

  initial(ext: Point[], n: number, closed: boolean): Pair[] {
    const polygon = ext.slice(1, n + 1);
    const out: Pair[] = [];
    for (let k = 0; k < n; k++) {
      const t = circleTangent(ext[k], ext[k + 1], ext[k + 2]) ?? directionOfRun(polygon, k, closed) ?? [1, 0];
      out.push({ p: ext[k + 1], n: rightNormal(t) });
    }
    return out;
  }
}

export const rule = (p: Params): CircleSpline => new CircleSpline(p.degree);
