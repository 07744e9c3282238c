/** `incircle_spline`: Lane–Riesenfeld with circle averages from the points where each edge touches the
 * circle tangent to it and its neighbours (docs/schemes.md §6); the core's rules/incircle_spline.rs. */

import type { Pair, PairRule } from "../pairs.js";
import { TURN_SINE } from "../thresholds.js";
import { lerp, type Point, rightNormal, sub } from "../vec.js";
import { directionOfRun, unit } from "./circle_spline.js";
import type { Params } from "./index.js";
import { Lian4 } from "./lian4.js";

const TURNS = new Lian4(1, TURN_SINE);
/** The smallest positive normal float64 (2⁻¹⁰²²). */
const MIN_NORMAL = 2.2250738585072014e-308;

export class IncircleSpline implements PairRule {
  readonly kind = "pairs";
  constructor(readonly degree: number) {}

  initialLen(n: number, closed: boolean, keepEnds: boolean): number {
    if (closed) return n;
    return keepEnds ? n + 1 : Math.max(0, n - 1);
  }

  minPoints(closed: boolean, keepEnds: boolean): number {
    if (closed) return 3;
    return keepEnds ? Math.max(2, this.degree - 2) : this.degree + 2;
  }

  initial(ext: Point[], n: number, closed: boolean, keepEnds: boolean): Pair[] {
    const edges = closed ? n : n - 1;
    const turn = (k: number) => {
      const i = closed && k === n ? 0 : k;
      return TURNS.vertex(ext[i], ext[i + 1], ext[i + 2]);
    };
    const point = (k: number): Point => ext[closed && k === n ? 1 : k + 1];
    const polygon = ext.slice(1, n + 1);
    const out: Pair[] = [];
    let start = turn(0);
    for (let k = 0; k < edges; k++) {
      const end = turn(k + 1);
      const p = point(k);
      const q = point(k + 1);
      const sum = start.halfTan + end.halfTan;
      const convex = start.direction === end.direction && start.direction !== 0 && sum >= MIN_NORMAL && Number.isFinite(sum);
      const direction = unit(sub(q, p)) ?? directionOfRun(polygon, k, closed) ?? [1, 0];
      out.push({ p: lerp(p, q, convex ? start.halfTan / sum : 0.5), n: rightNormal(direction) });
      start = end;
    }
    if (!closed && keepEnds) return [{ p: ext[1], n: out[0].n }, ...out, { p: ext[n], n: out[edges - 1].n }];
    return out;
  }
}

export const rule = (p: Params): IncircleSpline => new IncircleSpline(p.degree);
