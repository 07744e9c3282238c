// Cheap invariants of the port: lian4 keeps regular polygons tangent to their incircle, reversal,
// cyclic shift, and bad input named as the core names it.
import { describe, expect, it } from "vitest";
import { InputError, levelSizes, type Point, Scheme, schemes, subdivide, subdivideLevels } from "../src/index.js";

const regular = (n: number, radius = 1, phase = 0.3): Point[] =>
  Array.from({ length: n }, (_, k) => {
    const t = phase + (2 * Math.PI * k) / n;
    // The vertices of a regular n-gon whose incircle has this radius.
    const r = radius / Math.cos(Math.PI / n);
    return [r * Math.cos(t) + 5, r * Math.sin(t) - 2];
  });

function edgeDistances(points: Point[], centre: Point): number[] {
  return points.map((p, i) => {
    const q = points[(i + 1) % points.length];
    const [ex, ey] = [q[0] - p[0], q[1] - p[1]];
    return Math.abs(ex * (centre[1] - p[1]) - ey * (centre[0] - p[0])) / Math.hypot(ex, ey);
  });
}

describe("lian4", () => {
  for (const n of [3, 4, 5, 6, 8, 12]) {
    it(`keeps every edge of a regular ${n}-gon tangent to its incircle over 10 levels`, () => {
      const out = subdivide(regular(n), "lian4", 10);
      expect(out.length).toBe(n * 2 ** 10);
      const worst = Math.max(...edgeDistances(out, [5, -2]).map((d) => Math.abs(d - 1)));
      expect(worst).toBeLessThan(1e-13);
    });
  }

  it("falls back to Chaikin where the polygon is not locally convex", () => {
    // A star: every edge joins a convex tip to a reflex notch, so no edge is locally convex.
    const star: Point[] = Array.from({ length: 10 }, (_, k) => {
      const r = k % 2 ? 0.4 : 1;
      return [r * Math.cos((Math.PI * k) / 5), r * Math.sin((Math.PI * k) / 5)];
    });
    const chaikin = subdivide(star, "chaikin", 1);
    for (const kappa of [1, 0.5]) {
      const lian = subdivide(star, "lian4", 1, {}, { kappa });
      expect(Math.max(...lian.map((p, i) => Math.hypot(p[0] - chaikin[i][0], p[1] - chaikin[i][1])))).toBeLessThan(1e-15);
    }
  });
});

describe("every scheme", () => {
  const polygon: Point[] = [
    [0, 0],
    [4, 0],
    [5, 3],
    [1, 4],
    [-1, 2],
  ];
  for (const { name } of schemes()) {
    // nasri is asymmetric as printed in the paper (docs/schemes.md §4.2): reversal does not hold for it.
    it.skipIf(name === "nasri")(`${name}: reversing the input reverses the output (closed, up to a cyclic shift)`, () => {
      const forward = subdivide(polygon, name, 3);
      const backward = subdivide([...polygon].reverse(), name, 3).reverse();
      // The reversed canonical order starts elsewhere: find the shift that matches the first point.
      const shift = backward.findIndex((p) => Math.hypot(p[0] - forward[0][0], p[1] - forward[0][1]) < 1e-9);
      expect(shift).toBeGreaterThanOrEqual(0);
      const worst = Math.max(
        ...forward.map((p, i) => {
          const q = backward[(i + shift) % backward.length];
          return Math.hypot(p[0] - q[0], p[1] - q[1]);
        }),
      );
      expect(worst).toBeLessThan(1e-12);
    });

    it(`${name}: open curves keep their ends`, () => {
      const out = subdivide(polygon, name, 3, { closed: false });
      expect(out[0]).toEqual(polygon[0]);
      expect(out[out.length - 1]).toEqual(polygon[polygon.length - 1]);
      expect(out.length).toBe(levelSizes(Scheme.named(name), polygon.length, 3, { closed: false })[3]);
    });
  }
});

describe("bad input", () => {
  const cases: [() => unknown, RegExp][] = [
    [
      () =>
        subdivide(
          [
            [0, 0],
            [1, NaN],
            [2, 2],
          ],
          "lian4",
        ),
      /point 1 has a non-finite coordinate/,
    ],
    [
      () =>
        subdivide(
          [
            [0, 0],
            [1, 1],
          ],
          "lian4",
        ),
      /a closed polygon needs at least 3 points, got 2/,
    ],
    [() => subdivide([[0, 0]], "chaikin", 1, { closed: false }), /an open polygon needs at least 2 points/],
    [
      () =>
        subdivide(
          [
            [0, 0],
            [1, 0],
            [0, 1],
          ],
          "lian4",
          -1,
        ),
      /levels must be a whole number/,
    ],
    [
      () =>
        subdivide(
          [
            [0, 0],
            [1, 0],
            [0, 1],
          ],
          "lian4",
          65,
        ),
      /at most 64/,
    ],
    [
      () =>
        subdivide(
          [
            [0, 0],
            [1, 0],
            [0, 1],
          ],
          "hexagonal",
        ),
      /unknown scheme "hexagonal" \(known: chaikin/,
    ],
    [() => Scheme.named("lian4", { kappa: 0 }), /kappa = 0 is out of range, expected a finite number > 0/],
    [() => Scheme.named("dlg4", { w: 1 }), /w = 1 is out of range/],
    [() => Scheme.named("chaikin", { w: 0.1 }), /chaikin has no parameter "w" \(it takes no parameters\)/],
    [
      () =>
        subdivide(
          [
            [0, 0],
            [1, 0],
            [0, 1],
          ],
          "chaikin",
          30,
          { maxPoints: 1000 },
        ),
      /over the budget of 1000 points/,
    ],
    [
      () =>
        subdivide(
          [
            [0, 0],
            [1, "x"],
            [0, 1],
          ] as unknown as Point[],
          "lian4",
        ),
      /point 1 must be \[x, y\]/,
    ],
  ];
  for (const [call, message] of cases) {
    it(String(message), () => {
      expect(call).toThrow(InputError);
      expect(call).toThrow(message);
    });
  }

  it("schemes are immutable and withParams makes a new one", () => {
    const base = Scheme.named("lian4");
    const tight = base.withParams({ kappa: 0.9 });
    expect(base.params.kappa).toBe(1);
    expect(tight.params.kappa).toBe(0.9);
    expect(() => {
      (base as unknown as { params: object }).params = {};
    }).toThrow();
  });
});

describe("subdivideLevels", () => {
  it("gives every level exactly as subdivide does, open and closed", () => {
    const polygon: Point[] = [
      [0, 0],
      [4, 0],
      [5, 3],
      [1, 4],
      [-1, 2],
    ];
    for (const { name } of schemes()) {
      for (const closed of [true, false]) {
        const all = subdivideLevels(polygon, name, 5, { closed });
        expect(all.length).toBe(6);
        for (const [l, level] of all.entries()) expect(level).toEqual(subdivide(polygon, name, l, { closed }));
      }
    }
  });
});
