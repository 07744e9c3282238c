// The npm package as published: the ES modules and type declarations that `npm run build:lib` writes
// to lib/ (make test-web builds them first) give what the sources give.
import { existsSync } from "node:fs";
import { join } from "node:path";
import { describe, expect, it } from "vitest";
import * as source from "../src/index.js";

const LIB = join(__dirname, "..", "lib", "index.js");

describe("the built package", () => {
  it("exists, declares its types and exports what the sources export", async () => {
    expect(existsSync(LIB)).toBe(true);
    expect(existsSync(LIB.replace(/\.js$/, ".d.ts"))).toBe(true);
    const built = await import(LIB);
    expect(Object.keys(built).sort()).toEqual(Object.keys(source).sort());
    const triangle: [number, number][] = [
      [0, 0],
      [4, 0],
      [1, 3],
    ];
    for (const { name } of source.schemes()) {
      expect(built.subdivide(triangle, name, 3)).toEqual(source.subdivide(triangle, name, 3));
    }
  });
});
