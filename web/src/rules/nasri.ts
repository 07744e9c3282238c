/** `nasri`: the biarc scheme of Nasri et al. as printed in (19)–(21) — asymmetric, as printed. */

import type { LocalRule } from "../local.js";
import { length, lerp, type Point, sub } from "../vec.js";

export class Nasri implements LocalRule<number> {
  readonly vertexSlots = 0;
  readonly edgeSlots = 2;

  vertex(prev: Point, p: Point, next: Point): number {
    const legs = length(sub(p, prev)) + length(sub(next, p));
    if (legs === 0) return 0.5;
    return legs / (legs + length(sub(next, prev)));
  }

  flat(): number {
    return 0.5;
  }

  vertexPoints(): void {}

  edgePoints(p: Point, q: Point, tp: number, tq: number, out: Point[]): void {
    out.push(lerp(p, q, tp / 2), lerp(q, p, (1 - tq) / 2));
  }
}

export const rule = (): Nasri => new Nasri();
