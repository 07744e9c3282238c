// The README's TypeScript examples run against the sources (`from "circlecut"` is this package).
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { expect, it } from "vitest";

it("every ts block of the README runs", async () => {
  const readme = readFileSync(join(__dirname, "..", "..", "README.md"), "utf8");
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
