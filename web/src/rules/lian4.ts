/** `lian4`: Lian's circular-invariant 4-point corner cutting (the paper's (25)–(29)), κ read as in
 * docs/schemes.md, with the adaptive Chaikin fallback. No trigonometry: `ω = tR/((R + κ)(t_k + t_{k+1}))`. */

import type { LocalRule } from "../local.js";
import { ZERO_LENGTH } from "../thresholds.js";
import { cross, dot, lengthSquared, lerp, type Point, sub } from "../vec.js";
import type { Params } from "./index.js";

interface Turn {
  direction: number;
  halfTan: number;
  share: number;
}

const FLAT: Turn = { direction: 0, halfTan: 0, share: 0 };

export class Lian4 implements LocalRule<Turn> {
  readonly vertexSlots = 0;
  readonly edgeSlots = 2;

  constructor(
    readonly kappa: number,
    readonly eps: number,
  ) {}

  vertex(prev: Point, p: Point, next: Point): Turn {
    const u = sub(p, prev);
    const v = sub(next, p);
    const uu = lengthSquared(u);
    const vv = lengthSquared(v);
    if (!(uu >= ZERO_LENGTH * ZERO_LENGTH && vv >= ZERO_LENGTH * ZERO_LENGTH)) return FLAT;
    const lengths = Math.sqrt(uu * vv);
    const c = cross(u, v);
    const d = dot(u, v);
    if (Math.abs(c) <= this.eps * lengths) return FLAT;
    const halfTan = d >= 0 ? Math.abs(c) / (lengths + d) : (lengths - d) / Math.abs(c);
    return { direction: c > 0 ? 1 : -1, halfTan, share: this.radiusShare(halfTan) };
  }

  flat(): Turn {
    return FLAT;
  }

  private radiusShare(t: number): number {
    const k = this.kappa;
    let r: number;
    if (t < 1e150 && k < 1e150) r = Math.sqrt(t * t + k * k);
    else {
      const [big, small] = t > k ? [t, k] : [k, t];
      r = big * Math.sqrt(1 + (small / big) * (small / big));
    }
    return r / (r + k);
  }

  vertexPoints(): void {}

  edgePoints(p: Point, q: Point, a: Turn, b: Turn, out: Point[]): void {
    const sum = a.halfTan + b.halfTan;
    let w1 = 0.25;
    let w2 = 0.25;
    // Chaikin also where the sum is no normal number (a tangent that underflows with eps = 0, or
    // overflows): 1 / sum would not be finite, and neither would the points.
    if (a.direction === b.direction && a.direction !== 0 && sum >= MIN_NORMAL && Number.isFinite(sum)) {
      const inverse = 1 / sum;
      w1 = a.halfTan * a.share * inverse;
      w2 = b.halfTan * b.share * inverse;
    }
    out.push(lerp(p, q, w1), lerp(q, p, w2));
  }
}

/** The smallest positive normal float64 (2⁻¹⁰²²). */
const MIN_NORMAL = 2.2250738585072014e-308;

export const rule = (p: Params): Lian4 => new Lian4(p.kappa, p.eps);
