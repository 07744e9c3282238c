/** Points in the plane and the few operations the rules need, in float64 like the core. */
export type Point = [number, number];

export const sub = (a: Point, b: Point): Point => [a[0] - b[0], a[1] - b[1]];
export const add = (a: Point, b: Point): Point => [a[0] + b[0], a[1] + b[1]];
export const scale = (a: Point, s: number): Point => [a[0] * s, a[1] * s];
export const dot = (a: Point, b: Point): number => a[0] * b[0] + a[1] * b[1];
export const cross = (a: Point, b: Point): number => a[0] * b[1] - a[1] * b[0];
export const lengthSquared = (a: Point): number => a[0] * a[0] + a[1] * a[1];
export const length = (a: Point): number => Math.sqrt(lengthSquared(a));
/** `p + t(q − p)`: a repeated vertex stays exactly repeated. */
export const lerp = (p: Point, q: Point, t: number): Point => [p[0] + (q[0] - p[0]) * t, p[1] + (q[1] - p[1]) * t];
export const rightNormal = (a: Point): Point => [a[1], -a[0]];

/** Unit turn at `p`: sine, cosine and the two edge lengths; null when an edge has (almost) no length. */
export function unitTurn(prev: Point, p: Point, next: Point, zeroLength: number): [number, number, number, number] | null {
  const u = sub(p, prev);
  const v = sub(next, p);
  const lu = length(u);
  const lv = length(v);
  if (!(lu >= zeroLength && lv >= zeroLength)) return null;
  const uu = scale(u, 1 / lu);
  const vv = scale(v, 1 / lv);
  return [cross(uu, vv), dot(uu, vv), lu, lv];
}
