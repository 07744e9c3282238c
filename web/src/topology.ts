/** Closed and open polygons, and the phantom vertices beyond an open polygon's ends (docs/schemes.md). */

import { ZERO_LENGTH } from "./thresholds.js";
import { add, dot, length, lengthSquared, type Point, scale, sub } from "./vec.js";

export type Phantom = "straight" | "mirror";
export interface Padding {
  before: number;
  after: number;
}

const straight = (a: Point, b: Point): Point => sub(scale(a, 2), b);

/** `q` reflected in the perpendicular bisector of `ab`; the straight continuation when `ab` has no length. */
function reflectInBisector(q: Point, a: Point, b: Point): Point {
  const d = sub(b, a);
  if (length(d) < ZERO_LENGTH) return straight(a, b);
  const mid = scale(add(a, b), 0.5);
  return sub(q, scale(d, (2 * dot(sub(q, mid), d)) / lengthSquared(d)));
}

/** The polygon with `pad.before` points before it and `pad.after` after: wrapped, or phantoms. */
export function padded(points: Point[], closed: boolean, pad: Padding, phantom: Phantom): Point[] {
  const n = points.length;
  const before: Point[] = [];
  const after: Point[] = [];
  if (closed) {
    for (let j = pad.before; j >= 1; j--) before.push(points[(n - (j % n)) % n]);
    for (let j = 0; j < pad.after; j++) after.push(points[j % n]);
    return [...before, ...points, ...after];
  }
  if (pad.before > 0) {
    const first = phantom === "mirror" && n >= 3 ? reflectInBisector(points[2], points[0], points[1]) : straight(points[0], points[1]);
    const ext: Point[] = [first];
    for (let j = 2; j <= pad.before; j++) ext.unshift(straight(ext[0], j === 2 ? points[0] : ext[1]));
    before.push(...ext);
  }
  if (pad.after > 0) {
    const last =
      phantom === "mirror" && n >= 3
        ? reflectInBisector(points[n - 3], points[n - 1], points[n - 2])
        : straight(points[n - 1], points[n - 2]);
    after.push(last);
    for (let j = 1; j < pad.after; j++) after.push(straight(after[j - 1], j === 1 ? points[n - 1] : after[j - 2]));
  }
  return [...before, ...points, ...after];
}
