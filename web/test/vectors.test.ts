// Every golden vector of tests/vectors (written by the core through `make vectors`), to 1e-12 relative.
import { readdirSync, readFileSync } from "node:fs";
import { join } from "node:path";
import { describe, expect, it } from "vitest";
import { type Point, Scheme, schemes, subdivide } from "../src/index.js";

const DIR = join(__dirname, "..", "..", "tests", "vectors");
const files = readdirSync(DIR).filter((f) => f.endsWith(".json") && f !== "schema.json");

describe("golden vectors", () => {
  it("cover every scheme of the registry", () => {
    expect(files.map((f) => f.replace(".json", "")).sort()).toEqual(
      schemes()
        .map((s) => s.name)
        .sort(),
    );
  });

  for (const file of files) {
    const data = JSON.parse(readFileSync(join(DIR, file), "utf8"));
    describe(data.scheme, () => {
      it("has the registry's defaults", () => {
        const scheme = Scheme.named(data.scheme);
        expect(scheme.params).toEqual(data.defaults);
      });
      for (const c of data.cases) {
        it(c.name, () => {
          const out = subdivide(c.input as Point[], data.scheme, c.levels, { closed: c.closed, keepEnds: c.keep_ends }, c.params);
          expect(out.length).toBe(c.output.length);
          const size = Math.max(1, ...c.output.flat().map(Math.abs));
          let worst = 0;
          out.forEach((p, i) => {
            worst = Math.max(worst, Math.abs(p[0] - c.output[i][0]), Math.abs(p[1] - c.output[i][1]));
          });
          expect(worst / size).toBeLessThanOrEqual(1e-12);
        });
      }
    });
  }
});
