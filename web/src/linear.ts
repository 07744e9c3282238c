/** Linear schemes as data: per output slot a mask of (offset, weight) pairs, run as dense windows. */

import { InputError } from "./errors.js";
import { WEIGHT_SUM } from "./thresholds.js";
import type { Padding } from "./topology.js";
import type { Point } from "./vec.js";

export type Mask = [number, number][];

export class LinearRule {
  readonly padding: Padding;
  private readonly dense: number[][];

  constructor(
    readonly rules: Mask[],
    readonly vertexSlots: number,
  ) {
    if (rules.length < 2) throw new InputError(`a linear rule needs at least 2 slots, got ${rules.length}`);
    rules.forEach((mask, slot) => {
      const sum = mask.reduce((s, [, w]) => s + w, 0);
      if (!(Math.abs(sum - 1) <= WEIGHT_SUM)) throw new InputError(`slot ${slot}: weights sum to ${sum}, not 1`);
    });
    const offsets = rules.flat().map(([o]) => o);
    const lo = Math.min(0, ...offsets);
    const hi = Math.max(0, ...offsets);
    this.padding = { before: -lo, after: hi };
    const width = hi - lo + 1;
    this.dense = rules.map((mask) => {
      const row = new Array<number>(width).fill(0);
      for (const [o, w] of mask) row[o - lo] += w;
      return row;
    });
  }

  get arity(): number {
    return this.rules.length;
  }

  /** The points of slots `0 .. slots` for the window starting at `ext[k]`, summed in the core's order. */
  apply(ext: Point[], k: number, slots: number, out: Point[]): void {
    for (let s = 0; s < slots; s++) {
      const weights = this.dense[s];
      let x = 0;
      let y = 0;
      for (let j = 0; j < weights.length; j++) {
        x += weights[j] * ext[k + j][0];
        y += weights[j] * ext[k + j][1];
      }
      out.push([x, y]);
    }
  }
}
