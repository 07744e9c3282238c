/** `ratbez`: the rational-Bézier corner cutting (16)–(18), `s = sin(β/2)/(1 + sin(β/2))`. */

import type { LocalRule } from "../local.js";
import { ZERO_LENGTH } from "../thresholds.js";
import { lerp, type Point, unitTurn } from "../vec.js";

function halfInteriorSine(prev: Point, p: Point, next: Point): number {
  const turn = unitTurn(prev, p, next, ZERO_LENGTH);
  if (turn === null) return 1;
  const [sine, cosine] = turn;
  return cosine >= 0 ? Math.sqrt((1 + cosine) / 2) : Math.abs(sine) / Math.sqrt(2 * (1 - cosine));
}

export class RatBez implements LocalRule<number> {
  readonly vertexSlots = 0;
  readonly edgeSlots = 2;

  vertex(prev: Point, p: Point, next: Point): number {
    const h = halfInteriorSine(prev, p, next);
    return h / (1 + h);
  }

  flat(): number {
    return 0.5;
  }

  vertexPoints(): void {}

  edgePoints(p: Point, q: Point, sp: number, sq: number, out: Point[]): void {
    out.push(lerp(p, q, (1 - sp) / 2), lerp(q, p, (1 - sq) / 2));
  }
}

export const rule = (): RatBez => new RatBez();
