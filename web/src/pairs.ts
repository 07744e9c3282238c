/** Point-normal pairs, their circle average at weight ½ and one Lane–Riesenfeld level: the step the
 * circle-average schemes share (docs/schemes.md §6). The same arithmetic, in the same order, as the
 * core's rules/circle_average.rs and rules/lane_riesenfeld.rs, so that both give the same points. */

import { HAIRPIN } from "./thresholds.js";
import { cross, type Point } from "./vec.js";

/** A point of a level and the unit normal of the curve there (on its right-hand side). */
export interface Pair {
  readonly p: Point;
  readonly n: Point;
}

/** What a point-normal scheme adds to the shared level step: where its levels start. */
export interface PairRule {
  readonly kind: "pairs";
  /** `m`, 2 … 7: the uniform B-spline degree the scheme has with linear averages. */
  readonly degree: number;
  /** How many pairs the levels start from, for a polygon of `n` points. */
  initialLen(n: number, closed: boolean, keepEnds: boolean): number;
  /** The fewest points a polygon needs, so that no level has fewer points than the one before. */
  minPoints(closed: boolean, keepEnds: boolean): number;
  /** The first pairs, from the padded polygon (`ext[i + 1] = P_i`, wrapped or with mirror phantoms). */
  initial(ext: Point[], n: number, closed: boolean, keepEnds: boolean): Pair[];
}

/** The circle average of `a` and `b` at weight ½; within HAIRPIN of opposite normals, the linear one. */
export function circleAverage(a: Pair, b: Pair): Pair {
  const d: Point = [b.p[0] - a.p[0], b.p[1] - a.p[1]];
  const sum: Point = [a.n[0] + b.n[0], a.n[1] + b.n[1]];
  const length = Math.sqrt(sum[0] * sum[0] + sum[1] * sum[1]);
  const mid: Point = [a.p[0] + d[0] * 0.5, a.p[1] + d[1] * 0.5];
  if (!(length > HAIRPIN)) {
    const chord = Math.sqrt(d[0] * d[0] + d[1] * d[1]);
    const inverse = 1 / chord;
    return { p: mid, n: chord > 0 ? [d[1] * inverse, -d[0] * inverse] : a.n };
  }
  // tan(θ/4) = cross(n0, sum) / D, D = |sum|(1 + |sum|/2): one division gives 1/|sum| and 1/D.
  const denominator = length + 0.5 * (sum[0] * sum[0] + sum[1] * sum[1]);
  const reciprocal = 1 / (length * denominator);
  const inverse = denominator * reciprocal;
  const n: Point = [sum[0] * inverse, sum[1] * inverse];
  const tanQuarter = cross(a.n, sum) * (length * reciprocal);
  const off = 0.5 * tanQuarter;
  return { p: [mid[0] + d[1] * off, mid[1] + -d[0] * off], n };
}

/** Pairs one level makes from `n`. */
export function stepLen(degree: number, n: number, closed: boolean, keepEnds: boolean): number {
  if (closed) return 2 * n;
  return Math.max(0, 2 * n - degree) + (keepEnds ? 2 : 0);
}

/** One level: refine, then `m − 1` passes of averages of neighbours; open, the kept ends put back. */
export function levelPairs(input: Pair[], degree: number, closed: boolean, keepEnds: boolean): Pair[] {
  const n = input.length;
  let refined: Pair[] = [];
  for (let i = 0; i < n; i++) {
    refined.push(input[i]);
    if (i + 1 < n) refined.push(circleAverage(input[i], input[i + 1]));
    else if (closed) refined.push(circleAverage(input[i], input[0]));
  }
  for (let pass = 0; pass < degree - 1; pass++) {
    const next: Pair[] = [];
    const count = closed ? refined.length : refined.length - 1;
    for (let j = 0; j < count; j++) next.push(circleAverage(refined[j], refined[(j + 1) % refined.length]));
    refined = next;
  }
  return !closed && keepEnds ? [input[0], ...refined, input[n - 1]] : refined;
}
