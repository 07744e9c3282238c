// The editor's document without a browser: the address, the JSON files it reads, undo and redo.
import { describe, expect, it } from "vitest";
import { compute, DEFAULT_LAYERS, exportJson, exportSvg } from "../src/editor/draw.js";
import { checked, type Drawing, fromHash, fromJson, History, MAX_OUTPUT_POINTS, toHash } from "../src/editor/state.js";
import { subdivide } from "../src/index.js";

const drawing: Drawing = checked({
  points: [
    [0, 0],
    [4, 0],
    [1, 3],
  ],
  closed: true,
  scheme: "lian4",
  params: { kappa: 0.9 },
  levels: 4,
});

describe("the editor's document", () => {
  it("refuses a drawing whose output passes the point limit, with the count", () => {
    const pentagon: Drawing = {
      ...drawing,
      scheme: "lian3",
      params: {},
      points: [
        [0, 0],
        [4, 0],
        [5, 3],
        [2, 5],
        [-1, 3],
      ],
    };
    // A ternary scheme triples a closed polygon's points per level: 5 · 3^10 = 295,245.
    expect(() => checked({ ...pentagon, levels: 10 })).toThrow(
      /level 10 would draw 295,245 points, over the editor's limit of 250,000: choose fewer levels/,
    );
    expect(checked({ ...pentagon, levels: 9 }).levels).toBe(9);
    expect(MAX_OUTPUT_POINTS).toBe(250_000);
  });

  it("fills in default parameters and refuses bad drawings by name", () => {
    expect(drawing.params).toEqual({ kappa: 0.9, eps: 1e-12 });
    expect(() => checked({ ...drawing, levels: 11 })).toThrow(/levels must be a whole number from 0 to 10/);
    expect(() => checked({ ...drawing, scheme: "nope" })).toThrow(/unknown scheme "nope"/);
    expect(() =>
      checked({
        ...drawing,
        points: [
          [0, 0],
          [1, Infinity],
        ],
      }),
    ).toThrow(/point 1 must be \[x, y\]/);
  });

  it("round-trips through the address", () => {
    expect(fromHash(toHash(drawing))).toEqual(drawing);
    expect(fromHash("")).toBeNull();
    expect(() => fromHash(`#${encodeURIComponent('{"p": [[0, 0]], "c": true, "s": "lian4", "k": {"kappa": -1}, "l": 2}')}`)).toThrow(
      /kappa = -1/,
    );
  });

  it("exports the CLI's JSON with the curve, and reads it back as the same drawing", () => {
    const text = exportJson(drawing, compute(drawing, false));
    const data = JSON.parse(text);
    expect(data.points).toEqual(subdivide(drawing.points, "lian4", 4, {}, { kappa: 0.9 }));
    expect(data.closed).toBe(true);
    expect(fromJson(text, { ...drawing, points: [] })).toEqual(drawing);
  });

  it("reads the CLI's other JSON shapes as control polygons", () => {
    expect(fromJson("[[0, 0], [1, 0], [0, 1]]", drawing).points).toEqual([
      [0, 0],
      [1, 0],
      [0, 1],
    ]);
    expect(fromJson('{"points": [[0, 0], [2, 0]], "closed": false}', drawing)).toMatchObject({ closed: false, scheme: "lian4" });
    expect(fromJson('[{"points": [[5, 5], [6, 5], [5, 6]]}, {"points": [[0, 0], [1, 1]]}]', drawing).points[0]).toEqual([5, 5]);
    expect(() => fromJson("{", drawing)).toThrow(/^JSON: /);
    expect(() => fromJson('{"x": 1}', drawing)).toThrow(/curve object with "points"/);
  });

  it("undoes and redoes, and records only real changes", () => {
    const history = new History(drawing);
    history.commit({ ...drawing });
    expect(history.canUndo).toBe(false);
    history.commit({ ...drawing, levels: 2 });
    history.commit({ ...drawing, levels: 3 });
    expect(history.undo().levels).toBe(2);
    expect(history.undo().levels).toBe(4);
    expect(history.canUndo).toBe(false);
    expect(history.redo().levels).toBe(2);
    history.commit({ ...drawing, closed: false });
    expect(history.canRedo).toBe(false);
  });

  it("exports an SVG drawing of the curve, and no curve when the scheme cannot run", () => {
    const svg = exportSvg(drawing, compute(drawing, false), DEFAULT_LAYERS);
    expect(svg).toMatch(/^<svg xmlns="http:\/\/www.w3.org\/2000\/svg"/);
    expect(svg).toContain('class="curve"');
    expect(svg).toContain('class="incircle"'); // every triangle has one
    const two = {
      ...drawing,
      points: [
        [0, 0],
        [1, 0],
      ] as [number, number][],
    };
    const result = compute(two, false);
    expect(result.error).toMatch(/a closed polygon needs at least 3 points, got 2/);
    expect(exportSvg(two, result, DEFAULT_LAYERS)).not.toContain('class="curve"');
  });
});
