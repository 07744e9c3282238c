// The editor's document without a browser: the address, the JSON files it reads, undo and redo.
import { describe, expect, it } from "vitest";
import { compute } from "../src/editor/draw.js";
import { exportCurveJson, exportDxf, exportSvg, pathPoints } from "../src/editor/files.js";
import { checked, type Drawing, fromHash, fromJson, History, MAX_OUTPUT_POINTS, readHash, toDesign, toHash } from "../src/editor/state.js";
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

  it("keeps the view, the layers and the comb's scale in the address, and drops a view that makes no sense", () => {
    const extras = { view: { centre: [1.5, -2] as [number, number], span: 12.5 }, layers: ["curve", "grid"], comb: 2 };
    expect(readHash(toHash(drawing, extras))).toEqual({ drawing, extras });
    const broken = toHash(drawing).replace(/%7D$/, encodeURIComponent(',"v":[0,0,-1],"y":3,"q":"x"}'));
    expect(readHash(broken)).toEqual({ drawing, extras: {} });
  });

  it("exports the curve as the CLI's JSON: its points are the core's", () => {
    const data = JSON.parse(exportCurveJson(drawing, compute(drawing, false)));
    expect(data).toEqual({ points: subdivide(drawing.points, "lian4", 4, {}, { kappa: 0.9 }), closed: true });
    // Read back, the curve becomes a control polygon; the settings in use stay.
    const other = { ...drawing, scheme: "chaikin", params: {}, levels: 2 };
    expect(fromJson(JSON.stringify(data), other)).toEqual(checked({ ...other, points: data.points }));
  });

  it("saves a design file (control points and settings) and reads it back as the same drawing", () => {
    const text = toDesign(drawing);
    expect(JSON.parse(text)).toEqual({
      points: drawing.points,
      closed: true,
      design: { scheme: "lian4", params: { kappa: 0.9, eps: 1e-12 }, levels: 4 },
    });
    const other = checked({ ...drawing, scheme: "quintic", params: {}, levels: 1, points: [] });
    expect(fromJson(text, other)).toEqual(drawing);
    expect(() => fromJson('{"points": [[0, 0], [1, 0], [0, 1]], "design": 3}', other)).toThrow(/"design" must be an object/);
    // The editor's earlier JSON (the curve, its control polygon and settings beside it) opens as its design.
    const earlier = { points: [[9, 9]], closed: true, control: drawing.points, scheme: "lian4", params: { kappa: 0.9 }, levels: 4 };
    expect(fromJson(JSON.stringify(earlier), other)).toEqual(drawing);
    expect(() => fromJson('{"points": [[0, 0], [1, 0], [0, 1]], "design": {"scheme": "lian4", "levels": 12}}', other)).toThrow(
      /levels must be a whole number from 0 to 10/,
    );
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

  it("exports SVG in drawing units: the paths hold the core's points exactly, y up inside one flip", () => {
    const svg = exportSvg(drawing, compute(drawing, false), { arcs: true, incircle: true });
    expect(svg).toMatch(/^<svg xmlns="http:\/\/www.w3.org\/2000\/svg" viewBox="[^"]+"/);
    expect(svg).toContain('<g transform="scale(1 -1)">');
    const d = (name: string) => svg.match(new RegExp(`<path class="${name}" d="([^"]*)"`))![1];
    const curve = pathPoints(d("curve"));
    expect(curve.closed).toBe(true);
    expect(curve.points).toEqual(subdivide(drawing.points, "lian4", 4, {}, { kappa: 0.9 }));
    expect(pathPoints(d("control")).points).toEqual(drawing.points);
    expect(d("arcs")).toMatch(/^M[^A]*A/);
    expect(svg).toContain('class="incircle"'); // every triangle has one
    // The viewBox frames every point (y mirrored) with a margin.
    const [x, y, w, h] = svg
      .match(/viewBox="([^"]+)"/)![1]
      .split(" ")
      .map(Number);
    for (const [px, py] of curve.points) {
      expect(px).toBeGreaterThan(x);
      expect(px).toBeLessThan(x + w);
      expect(-py).toBeGreaterThan(y);
      expect(-py).toBeLessThan(y + h);
    }
    // The design rides along, for the editor to read back.
    const metadata = svg.match(/<metadata id="circlecut-design">([^<]*)<\/metadata>/)![1];
    expect(fromJson(metadata, { ...drawing, points: [] })).toEqual(drawing);
  });

  it("exports no curve when the scheme cannot run", () => {
    const two = {
      ...drawing,
      points: [
        [0, 0],
        [1, 0],
      ] as [number, number][],
    };
    const result = compute(two, false);
    expect(result.error).toMatch(/a closed polygon needs at least 3 points, got 2/);
    expect(exportSvg(two, result, { arcs: false, incircle: true })).not.toContain('class="curve"');
  });

  it("exports DXF: one closed POLYLINE whose vertices are the core's points", () => {
    const text = exportDxf(drawing, compute(drawing, false));
    const lines = text.trim().split("\n");
    expect(lines.slice(0, 4)).toEqual(["0", "SECTION", "2", "ENTITIES"]);
    expect(lines.slice(-2)).toEqual(["0", "EOF"]);
    expect(lines[lines.indexOf("70") + 1]).toBe("1"); // closed
    const vertices: number[][] = [];
    lines.forEach((line, i) => {
      if (line === "VERTEX") vertices.push([Number(lines[i + 4]), Number(lines[i + 6])]);
    });
    expect(vertices).toEqual(subdivide(drawing.points, "lian4", 4, {}, { kappa: 0.9 }));
  });

  it("reads SVG path data by its end points, relative or absolute, first subpath only", () => {
    expect(pathPoints("M0,0 L4,0 l-3 3z")).toEqual({
      points: [
        [0, 0],
        [4, 0],
        [1, 3],
      ],
      closed: true,
    });
    expect(pathPoints("m1 1 2 0 h2 v2 C 9 9 9 9 7 5 M 100 100 L 200 200")).toEqual({
      points: [
        [1, 1],
        [3, 1],
        [5, 1],
        [5, 3],
        [7, 5],
      ],
      closed: false,
    });
    expect(() => pathPoints("M0 0 L1")).toThrow(/"L" needs 2 numbers/);
    expect(() => pathPoints("0 0")).toThrow(/must start with M/);
  });
});
