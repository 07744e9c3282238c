// The READMEs' TypeScript examples run against the sources (`from "circlecut"` is this package).
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { expect, it } from "vitest";

// The project's README and the npm package's own.
const READMES = [join(__dirname, "..", "..", "README.md"), join(__dirname, "..", "README.md")];

it.each(READMES)("every ts block of %s runs", async (path) => {
  const readme = readFileSync(path, "utf8");
  const blocks = [...readme.matchAll(/```ts\n([\s\S]*?)```/g)].map((m) => m[1]);
  expect(blocks.length).toBeGreaterThan(0);
  const folder = mkdtempSync(join(__dirname, ".readme-"));
  try {
    for (const [i, block] of blocks.entries()) {
      const file = join(folder, `block${i}.ts`);
      const source = block.replace(/from "circlecut"/g, `from ${JSON.stringify(join(__dirname, "..", "src", "index.js"))}`);
      writeFileSync(file, `${source}\nexport const ran = true;\n`);
      expect((await import(file)).ran).toBe(true);
    }
  } finally {
    rmSync(folder, { recursive: true, force: true });
  }
});
