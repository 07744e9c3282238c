/** The local frame the rules compute in: relative to the bounding-box centre, scaled by an exact power
 * of two only near the ends of the float64 range — so that a curve's decisions (is this turn above ε?)
 * do not depend on where it is, exactly as in the core. */
import type { Point } from "./vec.js";

const RANGE_EXPONENT = 100;

export interface Frame {
  origin: Point;
  factor: number;
  back: number;
}

/** Rounds half away from zero, as Rust's `f64::round`. */
const roundAway = (x: number): number => Math.sign(x) * Math.round(Math.abs(x));

export function frameAround(points: Point[]): Frame {
  let lo: Point = [points[0][0], points[0][1]];
  let hi: Point = [points[0][0], points[0][1]];
  for (const p of points) {
    lo = [Math.min(lo[0], p[0]), Math.min(lo[1], p[1])];
    hi = [Math.max(hi[0], p[0]), Math.max(hi[1], p[1])];
  }
  const origin: Point = [lo[0] * 0.5 + hi[0] * 0.5, lo[1] * 0.5 + hi[1] * 0.5];
  const half = Math.max(hi[0] - origin[0], origin[0] - lo[0], hi[1] - origin[1], origin[1] - lo[1]);
  if (half === 0 || (half < 2 ** RANGE_EXPONENT && half > 2 ** -RANGE_EXPONENT)) return { origin, factor: 1, back: 1 };
  const exponent = Math.min(1000, Math.max(-1000, -roundAway(Math.log2(half))));
  return { origin, factor: 2 ** exponent, back: 2 ** -exponent };
}

export const toLocal = (f: Frame, p: Point): Point => [(p[0] - f.origin[0]) * f.factor, (p[1] - f.origin[1]) * f.factor];
export const toWorld = (f: Frame, q: Point): Point => [q[0] * f.back + f.origin[0], q[1] * f.back + f.origin[1]];
