/** `lian3` (ternary, interpolating) and `lian3b` (binary): Lian–Wang–Yang's points lifted onto the
 * circle through three consecutive vertices (22)–(23), in a chord form without circumcentres. */

import type { LocalRule } from "../local.js";
import { TURN_SINE, ZERO_LENGTH } from "../thresholds.js";
import { add, lerp, type Point, scale, sub, unitTurn } from "../vec.js";
import type { Params } from "./index.js";

interface ArcPoints {
  left: Point;
  right: Point;
}

function reach(w: number, cosine: number, ratio: number): number {
  const b = w * cosine + ratio / 2;
  const c = w * (1 - w);
  const root = Math.sqrt(b * b + c);
  return b > 0 ? c / (b + root) : root - b;
}

export class Lian3 implements LocalRule<ArcPoints> {
  readonly edgeSlots = 2;
  readonly vertexSlots: number;

  constructor(
    readonly w: number,
    readonly ternary: boolean,
  ) {
    this.vertexSlots = ternary ? 1 : 0;
  }

  vertex(prev: Point, p: Point, next: Point): ArcPoints {
    const left = lerp(p, prev, this.w);
    const right = lerp(p, next, this.w);
    const turn = unitTurn(prev, p, next, ZERO_LENGTH);
    // A straight triple takes the circle rule's limit; one that folds back keeps the chord points.
    if (turn !== null && (Math.abs(turn[0]) > TURN_SINE || turn[1] > 0)) {
      const [, cosine, lu, lv] = turn;
      const u = scale(sub(p, prev), 1 / lu);
      const v = scale(sub(next, p), 1 / lv);
      return {
        left: sub(left, scale(v, lu * reach(this.w, cosine, lv / lu))),
        right: add(right, scale(u, lv * reach(this.w, cosine, lu / lv))),
      };
    }
    return { left, right };
  }

  vertexPoints(p: Point, _vp: ArcPoints, out: Point[]): void {
    if (this.ternary) out.push(p);
  }

  edgePoints(_p: Point, _q: Point, vp: ArcPoints, vq: ArcPoints, out: Point[]): void {
    out.push(vp.right, vq.left);
  }
}

export const rule = (p: Params): Lian3 => new Lian3(p.w, true);
