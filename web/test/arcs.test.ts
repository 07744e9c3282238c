// The TypeScript arc fitter against the core's golden vectors (tests/vectors/arcs/fit.json, written by
// `make vectors`): the same pieces, of the same kinds, to 1e-12 relative.
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { describe, expect, it } from "vitest";
import { endTangent, fitArcs, type Piece, pathData, startTangent } from "../src/arcs.js";
import type { Point } from "../src/vec.js";

const data = JSON.parse(readFileSync(join(__dirname, "..", "..", "tests", "vectors", "arcs", "fit.json"), "utf8"));

const row = (p: Piece): (number | null)[] =>
  p.kind === "line" ? [...p.start, ...p.end, null, null, 0] : [...p.start, ...p.end, ...p.centre, p.sweep];

describe("arc fitter golden vectors", () => {
  for (const c of data.cases) {
    it(c.name, () => {
      const pieces = fitArcs(c.points as Point[], c.tolerance, c.closed, c.tangents ?? undefined);
      expect(pieces.length).toBe(c.pieces.length);
      const size = Math.max(1, ...(c.points as Point[]).flat().map(Math.abs));
      pieces.forEach((p, i) => {
        const want = c.pieces[i] as (number | null)[];
        const got = row(p);
        got.forEach((v, k) => {
          if (want[k] === null) expect(v).toBeNull();
          else expect(Math.abs((v as number) - (want[k] as number)) / size).toBeLessThanOrEqual(1e-12);
        });
      });
    });
  }

  it("joins its pieces end to start with one tangent", () => {
    const t = Array.from({ length: 40 }, (_, k) => (k / 40) * 6);
    const wave: Point[] = t.map((x) => [x, Math.sin(x)]);
    const pieces = fitArcs(wave, 1e-3, false);
    for (let k = 1; k < pieces.length; k++) {
      expect(pieces[k].start).toEqual(pieces[k - 1].end);
      const a = endTangent(pieces[k - 1]);
      const b = startTangent(pieces[k]);
      expect(Math.abs(Math.atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1]))).toBeLessThanOrEqual(1e-9);
    }
    expect(pathData(pieces, false)).toMatch(/^M0,0 A/);
  });

  it("refuses a bad tolerance and non-finite points in the core's words", () => {
    expect(() =>
      fitArcs(
        [
          [0, 0],
          [1, 0],
          [0, 1],
        ],
        0,
        true,
      ),
    ).toThrow(/tolerance = 0 is out of range/);
    expect(() =>
      fitArcs(
        [
          [0, 0],
          [Number.NaN, 0],
          [0, 1],
        ],
        0.1,
        true,
      ),
    ).toThrow(/point 1 has a non-finite/);
  });
});
