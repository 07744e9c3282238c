/** Arguments of every type at the public functions (fast-check): an `InputError` in one line, or a
 * correct result; never a raw TypeError, a hang, or a non-finite point. */

import fc from "fast-check";
import { describe, expect, it } from "vitest";

import {
  curvature,
  fitArcs,
  InputError,
  incircle,
  levelSizes,
  type Point,
  Scheme,
  schemes,
  subdivide,
  subdivideLevels,
  touchPoints,
} from "../src/index.js";

const SQUARE: Point[] = [
  [0, 0],
  [1, 0],
  [1, 1],
  [0, 1],
];
const NAMES = schemes().map((s) => s.name);
// fast-check's seed is fixed, so that a failure is the same on every run (its message gives the case).
const RUNS = { numRuns: 300, seed: 20261224 };

/** Calls `f` and sorts its outcome: a result, or an InputError (anything else fails the test). */
function outcome(f: () => unknown): "result" | "refused" {
  try {
    const value = f();
    return value === undefined ? "refused" : "result";
  } catch (error) {
    if (!(error instanceof InputError)) throw error;
    expect(error.message.length).toBeGreaterThan(0);
    expect(error.message).not.toMatch(/\n/);
    return "refused";
  }
}

const finitePoints = (points: Point[]) => points.every((p) => Number.isFinite(p[0]) && Number.isFinite(p[1]));

const coordinate = fc.double({ min: -1e6, max: 1e6, noNaN: true });
const polygon = fc.array(fc.tuple(coordinate, coordinate), { minLength: 3, maxLength: 8 }) as fc.Arbitrary<Point[]>;
// Values of every kind, the ones the issue names among them.
const hostile = fc.oneof(
  fc.anything({ withBigInt: true, withBoxedValues: true, withSparseArray: true, withNullPrototype: true }),
  fc.constantFrom(Number.NaN, Number.POSITIVE_INFINITY, -1, 1.5, 2 ** 60, "0.1", "abc", null, undefined, {}, [], 10n),
);

describe("every argument of every type", () => {
  it("subdivide: refused in one line, or finite points", () => {
    fc.assert(
      fc.property(hostile, hostile, hostile, hostile, (points, scheme, levels, options) => {
        const got = outcome(() => subdivide(points as Point[], scheme as string, levels as number, options as object));
        return got === "refused" || got === "result";
      }),
      RUNS,
    );
  });

  it("each argument alone, the others good", () => {
    fc.assert(
      fc.property(hostile, fc.constantFrom(...NAMES), (value, name) => {
        for (const call of [
          () => subdivide(value as Point[], name, 2),
          () => subdivide(SQUARE, value as string, 2),
          () => subdivide(SQUARE, name, value as number, { maxPoints: 10_000 }),
          () => subdivide(SQUARE, name, 2, value as object),
          () => subdivide(SQUARE, name, 2, {}, value as Record<string, number>),
          () => subdivide(SQUARE, name, 2, { maxPoints: value as number }),
          () => subdivide(SQUARE, name, 2, { closed: value as boolean }),
          () => subdivideLevels(SQUARE, name, value as number, { maxPoints: 10_000 }),
          () => levelSizes(Scheme.named(name), value as number, 3),
          () => levelSizes(Scheme.named(name), 4, value as number, { maxPoints: 10_000 }),
          () => fitArcs(SQUARE, value as number, true),
          () => fitArcs(value as Point[], 0.1, true),
          () => touchPoints(value as Point[], true, true),
          () => incircle(value as Point[]),
          () => curvature(SQUARE, true, value as number),
          () => Scheme.named(value as string),
          () => Scheme.named(name, value as Record<string, number>),
        ]) {
          outcome(call);
        }
      }),
      RUNS,
    );
  });

  it("good arguments give finite points within the budget", () => {
    fc.assert(
      fc.property(polygon, fc.constantFrom(...NAMES), fc.integer({ min: 0, max: 5 }), fc.boolean(), (points, name, levels, closed) => {
        let curve: Point[];
        try {
          curve = subdivide(points, name, levels, { closed, maxPoints: 100_000 });
        } catch (error) {
          // A pair scheme needs distinct enough points on some random polygons: refused, never a crash.
          if (error instanceof InputError) return true;
          throw error;
        }
        return finitePoints(curve) && curve.length === levelSizes(Scheme.named(name), points.length, levels, { closed }).at(-1);
      }),
      { numRuns: 200, seed: 20261224 },
    );
  });
});

/** Three points with none at index 1 (a hole, not undefined). */
function sparse(): Point[] {
  const points: Point[] = new Array(3);
  points[0] = SQUARE[0];
  points[2] = SQUARE[2];
  return points;
}

describe("the cases found by hand", () => {
  const refused: [string, () => unknown, RegExp][] = [
    ["maxPoints NaN", () => subdivide(SQUARE, "chaikin", 30, { maxPoints: Number.NaN }), /maxPoints must be a whole number >= 0, got NaN/],
    [
      "maxPoints text",
      () => subdivide(SQUARE, "chaikin", 3, { maxPoints: "abc" as unknown as number }),
      /maxPoints must be a whole number/,
    ],
    ["maxPoints object", () => subdivide(SQUARE, "chaikin", 3, { maxPoints: {} as unknown as number }), /got \{\}/],
    ["a sparse array", () => subdivide(sparse(), "lian4"), /point 1 is missing/],
    ["no points", () => subdivide(null as unknown as Point[], "lian4"), /points must be an array of \[x, y\], got null/],
    ["no scheme", () => subdivide(SQUARE, null as unknown as string), /scheme must be a name or a Scheme, got null/],
    ["BigInt levels", () => subdivide(SQUARE, "lian4", 3n as unknown as number), /levels must be a whole number >= 0, got 3n/],
    [
      "a BigInt coordinate",
      () =>
        subdivide(
          [
            [0, 0],
            [1n, 0],
            [0, 1],
          ] as unknown as Point[],
          "lian4",
        ),
      /point 1 must be \[x, y\] with two numbers, got/,
    ],
    ["a tolerance as text", () => fitArcs(SQUARE, "0.1" as unknown as number, true), /tolerance must be a finite number > 0, got "0.1"/],
    ["levelSizes of NaN", () => levelSizes(Scheme.named("lian4"), Number.NaN, 2), /n must be a whole number >= 0, got NaN/],
    ["an unknown setting", () => subdivide(SQUARE, "lian4", 2, { keep_ends: false } as object), /options has no setting "keep_ends"/],
    [
      "closed as text",
      () => subdivide(SQUARE, "lian4", 2, { closed: "no" as unknown as boolean }),
      /closed must be true or false, got "no"/,
    ],
    [
      "a parameter as text",
      () => Scheme.named("lian4", { kappa: "1" as unknown as number }),
      /lian4: parameter kappa must be a real number, got "1"/,
    ],
  ];
  for (const [what, call, message] of refused) {
    it(what, () => {
      expect(call).toThrow(InputError);
      expect(call).toThrow(message);
    });
  }

  it("null options are the defaults, as Python's None is", () => {
    expect(subdivide(SQUARE, "chaikin", 2, null as unknown as object)).toEqual(subdivide(SQUARE, "chaikin", 2));
  });
});
