// The editor's own geometry without a browser: where a click adds a point, the grid, handles, the
// comb's scale, the level colours, and lian4's circle at one edge against the literal construction.
import { describe, expect, it } from "vitest";
import {
  contrast,
  gridStep,
  handleRadius,
  insertionIndex,
  LEVEL_COLOURS,
  lian4Cut,
  quantileMagnitude,
  segmentDistance,
  snap,
} from "../src/editor/geometry.js";
import { type Point, subdivide } from "../src/index.js";

/** A small deterministic generator (mulberry32), so that a failure repeats. */
function random(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

function crosses(a: Point, b: Point, c: Point, d: Point): boolean {
  const side = (p: Point, q: Point, r: Point) => (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
  return side(a, b, c) * side(a, b, d) < 0 && side(c, d, a) * side(c, d, b) < 0;
}

/** Whether a closed polygon's edges cross one another. */
function selfCrossing(points: Point[]): boolean {
  const n = points.length;
  for (let i = 0; i < n; i++) {
    for (let j = i + 1; j < n; j++) {
      if (crosses(points[i], points[(i + 1) % n], points[j], points[(j + 1) % n])) return true;
    }
  }
  return false;
}

const insert = (points: Point[], index: number, at: Point): Point[] => [...points.slice(0, index), at, ...points.slice(index)];

describe("a click on empty canvas", () => {
  const square: Point[] = [
    [0, 0],
    [4, 0],
    [4, 4],
    [0, 4],
  ];

  it("goes into the nearest edge of a closed curve", () => {
    expect(insertionIndex(square, true, [2, -1])).toBe(1);
    expect(insertionIndex(square, true, [5, 2])).toBe(2);
    expect(insertionIndex(square, true, [-0.5, 3])).toBe(4);
    expect(insertionIndex(square, true, [2, 3.9])).toBe(3);
  });

  it("extends an open curve at its nearer end", () => {
    expect(insertionIndex(square, false, [-1, -1])).toBe(0);
    expect(insertionIndex(square, false, [-1, 5])).toBe(4);
    expect(insertionIndex([], true, [1, 1])).toBe(0);
    expect(insertionIndex([[0, 0]], true, [1, 1])).toBe(1);
  });

  it("never makes a simple polygon cross itself when some edge can take the point without a crossing", () => {
    const next = random(7);
    let tried = 0;
    for (let trial = 0; trial < 400; trial++) {
      // A star-shaped polygon (vertices by angle about the origin) is simple.
      const n = 3 + Math.floor(next() * 12);
      const angles = Array.from({ length: n }, () => next() * 2 * Math.PI).sort((a, b) => a - b);
      const polygon = angles.map((t) => [Math.cos(t) * (0.3 + next()), Math.sin(t) * (0.3 + next())] as Point);
      if (selfCrossing(polygon)) continue;
      const at: Point = [(next() - 0.5) * 3, (next() - 0.5) * 3];
      const possible = polygon.some((_, i) => !selfCrossing(insert(polygon, i + 1, at)));
      const chosen = insert(polygon, insertionIndex(polygon, true, at), at);
      if (possible) {
        tried++;
        expect(selfCrossing(chosen)).toBe(false);
      }
    }
    expect(tried).toBeGreaterThan(300);
  });

  it("measures the distance to a segment, its ends included", () => {
    expect(segmentDistance([2, 3], [0, 0], [4, 0])).toBe(3);
    expect(segmentDistance([7, 4], [0, 0], [4, 0])).toBe(5);
    expect(segmentDistance([1, 1], [0, 0], [0, 0])).toBe(Math.SQRT2);
  });
});

describe("the grid and the handles", () => {
  it("steps by 1, 2 or 5 times a power of ten, at least the asked pixels apart, and not twice that", () => {
    for (const scale of [0.013, 0.5, 1, 3.7, 24, 100, 999, 1e6]) {
      const step = gridStep(scale, 24);
      const mantissa = step / 10 ** Math.floor(Math.log10(step) + 1e-12);
      expect([1, 2, 5].some((m) => Math.abs(mantissa - m) < 1e-9)).toBe(true);
      expect(step * scale).toBeGreaterThanOrEqual(24 - 1e-9);
      expect(step * scale).toBeLessThan(24 * 2.5 + 1e-9);
    }
  });

  it("snaps onto grid nodes with the step's rounding removed", () => {
    expect(snap([0.29999, 1.04], 0.1)).toEqual([0.3, 1]);
    expect(snap([-7.4, 12.6], 5)).toEqual([-5, 15]);
    expect(snap([0.00123, -0.00049], 0.0005)).toEqual([0.001, -0.0005]);
  });

  it("shrinks handles where points crowd on screen, between 2.5 and 6 pixels", () => {
    const ring = (n: number) =>
      Array.from({ length: n }, (_, k) => [Math.cos((2 * Math.PI * k) / n), Math.sin((2 * Math.PI * k) / n)] as Point);
    expect(handleRadius(ring(8), 300)).toBe(6);
    const crowded = handleRadius(ring(200), 300); // edges of 9.4 px
    expect(crowded).toBeLessThan(6);
    expect(crowded).toBeGreaterThanOrEqual(2.5);
    expect(handleRadius(ring(2000), 300)).toBe(2.5);
  });
});

describe("the comb's scale and the level colours", () => {
  it("is set by the 95th percentile, which one spike does not move", () => {
    const values = Array.from({ length: 1000 }, (_, i) => Math.sin(i) * 2);
    const before = quantileMagnitude(values, 0.95);
    values[500] = 1e9;
    const after = quantileMagnitude(values, 0.95);
    expect(after).toBeGreaterThanOrEqual(before);
    expect(after - before).toBeLessThan(1e-3); // one rank up, not a billion
    expect(before).toBeLessThanOrEqual(2);
    expect(before).toBeGreaterThan(1.8);
    expect(quantileMagnitude([], 0.95)).toBe(0);
  });

  it("gives every intermediate level its own colour, each at least 3:1 against the white page", () => {
    expect(contrast("#000000", "#ffffff")).toBeCloseTo(21, 6);
    expect(contrast("#777777", "#ffffff")).toBeCloseTo(4.48, 2);
    expect(new Set(LEVEL_COLOURS).size).toBe(9); // levels 1 … 9 below level 10
    for (const colour of LEVEL_COLOURS) {
      expect(contrast(colour, "#ffffff")).toBeGreaterThanOrEqual(3);
      expect(colour).not.toBe("#1f5fbf"); // the final curve's
    }
  });
});

describe("lian4's circle at an edge", () => {
  const distanceToLine = (c: Point, a: Point, b: Point) =>
    Math.abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) / Math.hypot(b[0] - a[0], b[1] - a[1]);

  it("touches the lines of the edge and its two neighbours, and its tangents make the level-1 cuts", () => {
    const polygon: Point[] = [
      [0, 0],
      [5, -1],
      [7, 3],
      [3, 6],
      [-1, 4],
    ];
    const level1 = subdivide(polygon, "lian4", 1, { closed: true });
    const n = polygon.length;
    for (let k = 0; k < n; k++) {
      const cut = lian4Cut(polygon, true, k)!;
      // The core subdivides in a frame about the polygon's centre: equal to rounding.
      cut.cuts.forEach((p, i) => {
        const q = level1[2 * k + i];
        expect(Math.hypot(p[0] - q[0], p[1] - q[1])).toBeLessThan(1e-13 * 8);
      });
      const { centre, radius } = cut.circle!;
      const at = (i: number) => polygon[(i + n) % n];
      for (const i of [k - 1, k, k + 1]) expect(Math.abs(distanceToLine(centre, at(i), at(i + 1)) - radius)).toBeLessThan(1e-12 * radius);
      // The paper's steps: each cut point lies on the tangent perpendicular to c − P (P the edge's end).
      for (const [point, end] of [
        [cut.cuts[0], at(k)],
        [cut.cuts[1], at(k + 1)],
      ] as const) {
        const normal = [centre[0] - end[0], centre[1] - end[1]];
        const length = Math.hypot(normal[0], normal[1]);
        const reach = ((centre[0] - point[0]) * normal[0] + (centre[1] - point[1]) * normal[1]) / length;
        expect(Math.abs(reach - radius)).toBeLessThan(1e-9 * radius);
      }
    }
  });

  it("scales the circle by κ about the foot point, and is none where the rule falls back to Chaikin's", () => {
    const polygon: Point[] = [
      [0, 0],
      [4, 0],
      [4, 4],
      [0, 4],
    ];
    const one = lian4Cut(polygon, true, 0)!;
    const scaled = lian4Cut(polygon, true, 0, 0.5)!;
    expect(scaled.circle!.foot).toEqual(one.circle!.foot);
    expect(scaled.circle!.radius).toBeCloseTo(one.circle!.radius / 2, 14);
    const level1 = subdivide(polygon, "lian4", 1, { closed: true }, { kappa: 0.5 });
    for (const [i, p] of scaled.cuts.entries()) expect(Math.hypot(p[0] - level1[i][0], p[1] - level1[i][1])).toBeLessThan(1e-13 * 4);
    const notch: Point[] = [
      [0, 0],
      [4, 0],
      [2, 1],
      [4, 4],
      [0, 4],
    ];
    const fallback = lian4Cut(notch, true, 1)!;
    expect(fallback.circle).toBeNull();
    expect(fallback.cuts).toEqual([
      [3.5, 0.25],
      [2.5, 0.75],
    ]);
    expect(lian4Cut(polygon, false, 0)).toBeNull(); // an open curve's end edge has no neighbour on one side
  });
});
