/** `sabin_dodgson`: the circle-preserving 4-point interpolating scheme (Sabin & Dodgson 2005); the
 * linear 4-point rule only where a length is zero or the point would not be finite (docs/schemes.md §5). */

import type { LocalRule } from "../local.js";
import { ZERO_LENGTH } from "../thresholds.js";
import { add, length, type Point, rightNormal, scale, sub, unitTurn } from "../vec.js";

interface Bend {
  curvature: number;
  chord: number;
  prev: Point;
  next: Point;
}

const FALLBACK_TENSION = 1 / 16;

function circlePoint(b: Point, c: Point, vb: Bend, vc: Bend): Point | null {
  const ac = vb.chord;
  const bd = vc.chord;
  const edge = sub(c, b);
  const len = length(edge);
  if (ac < ZERO_LENGTH || bd < ZERO_LENGTH || len < ZERO_LENGTH) return null;
  const curvature = (bd * vb.curvature + ac * vc.curvature) / (ac + bd);
  const mu = ac / bd;
  const half = (curvature * len) / 2;
  const s = Math.min(half * half, 1); // ≤ 1 in exact arithmetic: clamped where rounding passes it
  const root = Math.sqrt(1 - s);
  const h = s / (1 + root);
  const lambda = (mu - 1) / (mu + 1) / (1 - (2 * h * mu) / ((mu + 1) * (mu + 1)));
  const ls = lambda * lambda * s;
  if (!(Number.isFinite(lambda) && ls <= 1)) return null;
  const y = ((curvature * len * len) / 4) * (1 / (1 + root) - (lambda * lambda) / (1 + Math.sqrt(1 - ls)));
  const point = add(add(scale(add(b, c), 0.5), scale(edge, lambda / 2)), scale(rightNormal(edge), y / len));
  return Number.isFinite(point[0]) && Number.isFinite(point[1]) ? point : null;
}

export class SabinDodgson implements LocalRule<Bend> {
  readonly vertexSlots = 1;
  readonly edgeSlots = 1;

  vertex(prev: Point, p: Point, next: Point): Bend {
    const chord = length(sub(next, prev));
    const turn = unitTurn(prev, p, next, ZERO_LENGTH);
    const curvature = turn !== null && chord >= ZERO_LENGTH ? (2 * turn[0]) / chord : 0;
    return { curvature, chord, prev, next };
  }

  vertexPoints(p: Point, _vp: Bend, out: Point[]): void {
    out.push(p);
  }

  edgePoints(b: Point, c: Point, vb: Bend, vc: Bend, out: Point[]): void {
    const w = FALLBACK_TENSION;
    out.push(circlePoint(b, c, vb, vc) ?? sub(scale(add(b, c), 0.5 + w), scale(add(vb.prev, vc.next), w)));
  }
}

export const rule = (): SabinDodgson => new SabinDodgson();
