// The built editor in a real browser: Debian's chromium driven by playwright-core, the page served
// from web/dist on localhost. Run by `make test` (after `vite build`); screenshots go to out/.
import { execFileSync } from "node:child_process";
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { createServer, type Server } from "node:http";
import { tmpdir } from "node:os";
import { extname, join, normalize } from "node:path";
import { pathToFileURL } from "node:url";
import { type Browser, chromium, type Page } from "playwright-core";
import { afterAll, beforeAll, describe, expect, it } from "vitest";
import { SCHEMES } from "../src/registry.js";

const ROOT = join(__dirname, "..", "..");
const DIST = join(__dirname, "..", "dist");
const OUT = join(ROOT, "out");
const PYTHON = process.env.CIRCLECUT_PYTHON ?? join(ROOT, ".venv", "bin", "python");
const CHROMIUM = process.env.CHROMIUM ?? "/usr/bin/chromium";
const TYPES: Record<string, string> = { ".html": "text/html", ".js": "text/javascript", ".css": "text/css", ".json": "application/json" };

// The browser's temporary profile goes in a folder of the suite's own, removed when it ends.
const PROFILES = mkdtempSync(join(tmpdir(), "circlecut-e2e-"));

let server: Server;
let base = "";
let browser: Browser;

beforeAll(async () => {
  if (!existsSync(join(DIST, "index.html"))) throw new Error("web/dist is missing: run `npm run build` first");
  server = createServer((request, response) => {
    const path = normalize(decodeURIComponent(new URL(request.url ?? "/", "http://x").pathname)).replace(/^(\.\.[/\\])+/, "");
    const file = join(DIST, path.endsWith("/") ? "index.html" : path);
    if (!file.startsWith(DIST) || !existsSync(file)) {
      response.writeHead(404).end();
      return;
    }
    response.writeHead(200, { "content-type": TYPES[extname(file)] ?? "application/octet-stream" }).end(readFileSync(file));
  });
  await new Promise<void>((resolve) => server.listen(0, "127.0.0.1", resolve));
  const address = server.address();
  base = `http://127.0.0.1:${typeof address === "object" && address ? address.port : 0}/`;
  const systemTmp = process.env.TMPDIR;
  process.env.TMPDIR = PROFILES; // playwright makes the profile under os.tmpdir()
  browser = await chromium.launch({
    executablePath: CHROMIUM,
    args: [
      "--headless",
      "--no-sandbox",
      "--disable-gpu",
      "--disable-quic",
      "--no-first-run",
      "--disable-background-networking",
      "--disable-component-update",
      "--disable-sync",
    ],
  });
  if (systemTmp === undefined) delete process.env.TMPDIR;
  else process.env.TMPDIR = systemTmp;
  mkdirSync(OUT, { recursive: true });
}, 60_000);

afterAll(async () => {
  await browser?.close();
  server?.close();
  rmSync(PROFILES, { recursive: true, force: true });
});

interface Probe {
  redrawMs: number;
  redraws: number;
  drawing: () => { points: [number, number][]; closed: boolean; scheme: string; params: Record<string, number>; levels: number };
  toScreen: (p: [number, number]) => [number, number];
}

const drawing = (page: Page) => page.evaluate(() => (window as unknown as { circlecut: Probe }).circlecut.drawing());
const count = async (page: Page) => (await drawing(page)).points.length;

async function open(page: Page, hash = ""): Promise<void> {
  await page.goto(base + hash);
  await page.waitForSelector("#canvas circle.handle");
}

/** The Python core's output for the same drawing. */
function pythonCurve(d: Awaited<ReturnType<typeof drawing>>): [number, number][] {
  const script =
    "import json, sys, circlecut; d = json.load(sys.stdin); " +
    "print(json.dumps(circlecut.subdivide(d['points'], d['scheme'], d['levels'], d['closed'], **d['params']).tolist()))";
  return JSON.parse(execFileSync(PYTHON, ["-c", script], { input: JSON.stringify(d) }).toString());
}

/** The editor's JSON export of its drawing, checked against the Python core's curve (to 1e-12). */
async function exportMatchesCore(page: Page): Promise<{ points: number[][]; closed: boolean }> {
  const state = await drawing(page);
  const [download] = await Promise.all([page.waitForEvent("download"), page.click("#export-json")]);
  const exported = JSON.parse(readFileSync((await download.path())!, "utf8"));
  const reference = pythonCurve(state);
  expect(exported.points.length).toBe(reference.length);
  const size = Math.max(...reference.flat().map(Math.abs));
  const worst = Math.max(
    ...exported.points.map((p: number[], i: number) => Math.max(Math.abs(p[0] - reference[i][0]), Math.abs(p[1] - reference[i][1]))),
  );
  expect(worst / size).toBeLessThanOrEqual(1e-12);
  return exported;
}

async function clickAt(page: Page, x: number, y: number): Promise<void> {
  const box = (await page.locator("#canvas").boundingBox())!;
  await page.mouse.click(box.x + x, box.y + y);
}

describe("the editor in chromium", () => {
  it("adds points by clicking, drags one, changes scheme, levels and closure, undoes", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await open(page);
    await page.click("#clear");
    expect(await count(page)).toBe(0);
    for (const [x, y] of [
      [200, 150],
      [500, 160],
      [520, 420],
      [230, 440],
    ])
      await clickAt(page, x, y);
    expect(await count(page)).toBe(4);

    // Drag point 0 by (+40, −30) pixels: it moves by that much in world units (y up).
    const before = (await drawing(page)).points[0];
    const handle = page.locator('circle[data-index="0"]');
    const at = (await handle.boundingBox())!;
    await page.mouse.move(at.x + at.width / 2, at.y + at.height / 2);
    await page.mouse.down();
    await page.mouse.move(at.x + at.width / 2 + 20, at.y + at.height / 2 - 15);
    await page.mouse.move(at.x + at.width / 2 + 40, at.y + at.height / 2 - 30);
    await page.mouse.up();
    const after = (await drawing(page)).points[0];
    const scale = await page.evaluate(() => (window as unknown as { circlecut: { view: () => { scale: number } } }).circlecut.view().scale);
    expect((after[0] - before[0]) * scale).toBeCloseTo(40, 0);
    expect((after[1] - before[1]) * scale).toBeCloseTo(30, 0);
    expect(await count(page)).toBe(4);

    await page.selectOption("#scheme", "chaikin");
    // The scheme's caveats, as the registry states them, stand under its name.
    expect(await page.locator("#caveats li").allTextContents()).toEqual(SCHEMES.find((s) => s.name === "chaikin")!.caveats);
    await page.locator("#levels").fill("3");
    expect(await page.textContent("#count")).toBe("32 points at level 3");
    expect(await page.locator("path.curve").count()).toBe(1);
    await page.uncheck("#closed");
    expect((await drawing(page)).closed).toBe(false);
    expect(await page.getAttribute("path.curve", "d")).not.toMatch(/Z$/); // drawn open
    await page.click("#undo");
    expect((await drawing(page)).closed).toBe(true);
    expect(await page.getAttribute("path.curve", "d")).toMatch(/Z$/);
    expect(await page.textContent("#count")).toBe("32 points at level 3");
    await page.click("#redo");
    expect((await drawing(page)).closed).toBe(false);
    await page.keyboard.press("Control+z");
    expect((await drawing(page)).closed).toBe(true);
    await page.screenshot({ path: join(OUT, "editor-edit.png") });
    await page.close();
  }, 60_000);

  it("inserts on an edge, deletes by key and by context menu, moves by keyboard", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await open(
      page,
      "#" +
        encodeURIComponent(
          JSON.stringify({
            p: [
              [0, 0],
              [4, 0],
              [4, 3],
              [0, 3],
            ],
            c: true,
            s: "lian4",
            k: {},
            l: 4,
          }),
        ),
    );
    const a = await page.evaluate(() => (window as unknown as { circlecut: Probe }).circlecut.toScreen([2, 0]));
    await clickAt(page, a[0], a[1]);
    const points = (await drawing(page)).points;
    expect(points.length).toBe(5);
    expect(points[1][0]).toBeCloseTo(2, 1);
    expect(points[1][1]).toBeCloseTo(0, 1);
    await page.locator('circle[data-index="1"]').focus();
    await page.keyboard.press("Delete");
    expect(await count(page)).toBe(4);
    await page.locator('circle[data-index="3"]').click({ button: "right" });
    expect(await count(page)).toBe(3);
    await page.locator('circle[data-index="0"]').focus();
    const x0 = (await drawing(page)).points[0][0];
    await page.keyboard.press("Shift+ArrowRight");
    expect((await drawing(page)).points[0][0]).toBeGreaterThan(x0);
    await page.close();
  }, 60_000);

  it("exports JSON equal to the Python core's curve, imports it back, keeps the drawing in the address", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await open(page);
    await page.selectOption("#preset", "irregular_star");
    await page.selectOption("#scheme", "lian4");
    await page.fill("#param-kappa", "0.9");
    await page.locator("#param-kappa").dispatchEvent("change");
    await page.locator("#levels").fill("5");
    const state = await drawing(page);
    expect(state.params.kappa).toBe(0.9);
    const exported = await exportMatchesCore(page);
    writeFileSync(join(OUT, "editor-export.json"), JSON.stringify(exported));
    expect(exported.closed).toBe(true);

    // Import it back: into a cleared editor, by paste.
    await page.click("#clear");
    await page.fill("#paste", JSON.stringify(exported));
    await page.click("#import-paste");
    expect(await drawing(page)).toEqual(state);

    // The address holds the drawing: a fresh page on it shows the same one.
    const url = page.url();
    const again = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await again.goto(url);
    await again.waitForSelector("#canvas circle.handle");
    expect(await drawing(again)).toEqual(state);

    const [svg] = await Promise.all([again.waitForEvent("download"), again.click("#export-svg")]);
    const text = readFileSync((await svg.path())!, "utf8");
    expect(text).toContain('<path class="curve"');
    await again.close();

    await page.fill("#paste", '{"points": [[0, 0], [1, "x"]]}');
    await page.click("#import-paste");
    expect(await page.textContent("#status")).toContain("point 1 must be [x, y]");
    expect(await drawing(page)).toEqual(state);
    await page.close();
  }, 60_000);

  it("runs the circle-average schemes with a whole-number degree, as the Python core does", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await open(page);
    await page.selectOption("#preset", "scalene_triangle");
    for (const name of ["incircle_spline", "circle_spline"]) {
      await page.selectOption("#scheme", name);
      expect(await page.getAttribute("#param-degree", "step")).toBe("1");
      await page.fill("#param-degree", "5");
      await page.locator("#param-degree").dispatchEvent("change");
      await page.locator("#levels").fill("4");
      expect((await drawing(page)).params.degree).toBe(5);
      await exportMatchesCore(page);
      // A degree that is no whole number is refused in the registry's words, and the last good one stays.
      await page.fill("#param-degree", "2.5");
      await page.locator("#param-degree").dispatchEvent("change");
      expect(await page.textContent("#status")).toContain("a whole number in 2 ... 7");
      expect((await drawing(page)).params.degree).toBe(5);
    }
    await page.close();
  }, 60_000);

  it("draws and exports the curve as arcs: lian4's triangle is its incircle, two arcs", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await open(page);
    await page.selectOption("#preset", "scalene_triangle");
    await page.selectOption("#scheme", "lian4");
    await page.locator("#levels").fill("6");
    await page.check('#layers input[data-layer="arcs"]');
    const arcs = page.locator('#canvas path[data-layer="arcs"]');
    expect(await arcs.getAttribute("data-arcs")).toBe("2");
    expect(await arcs.getAttribute("data-segments")).toBe("0");
    expect(await arcs.getAttribute("d")).toMatch(/^M-?\d+,-?\d+ ?A/);
    const [svg] = await Promise.all([page.waitForEvent("download"), page.click("#export-svg")]);
    const text = readFileSync((await svg.path())!, "utf8");
    expect(text).toMatch(/<path class="arcs"[^>]* d="M[^"]*A/);
    // An irregular shape gets more pieces, still all arcs: a smooth curve has no straight runs.
    await page.selectOption("#preset", "irregular_star");
    expect(Number(await arcs.getAttribute("data-arcs"))).toBeGreaterThan(2);
    await page.close();
  }, 60_000);

  it("shows every layer, the presets and the incircle, at desktop and phone widths", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await open(page);
    await page.selectOption("#preset", "scalene_triangle");
    for (const layer of ["levels", "vertices", "comb"]) await page.check(`#layers input[data-layer="${layer}"]`);
    for (const layer of ["control", "levels", "curve", "vertices", "comb", "incircle"]) {
      expect(await page.locator(`#canvas [data-layer="${layer}"]`).count()).toBeGreaterThan(0);
    }
    await page.uncheck('#layers input[data-layer="control"]');
    expect(await page.locator('#canvas [data-layer="control"]').count()).toBe(0);
    await page.check('#layers input[data-layer="control"]');
    await page.selectOption("#preset", "t_shape");
    expect(await count(page)).toBe(12);
    expect(await page.locator('#canvas [data-layer="incircle"]').count()).toBe(0); // no incircle
    await page.selectOption("#preset", "square");
    await page.uncheck('#layers input[data-layer="vertices"]');
    await page.uncheck('#layers input[data-layer="levels"]');
    await page.screenshot({ path: join(OUT, "editor-desktop.png") });

    // The README's picture (docs/editor.png is this file): a tangential pentagon, its incircle and levels.
    await page.selectOption("#preset", "tangential_pentagon");
    await page.locator("#levels").fill("5");
    await page.check('#layers input[data-layer="levels"]');
    await page.uncheck('#layers input[data-layer="comb"]');
    await page.screenshot({ path: join(OUT, "editor-readme.png") });

    const phone = await browser.newPage({ viewport: { width: 390, height: 844 }, isMobile: true, hasTouch: true });
    await phone.goto(page.url());
    await phone.waitForSelector("#canvas circle.handle");
    const stage = (await phone.locator("#stage").boundingBox())!;
    const controls = (await phone.locator("#controls").boundingBox())!;
    expect(controls.y).toBeGreaterThanOrEqual(stage.y + stage.height - 1); // stacked below the drawing
    expect(controls.width).toBeLessThanOrEqual(390);
    await phone.screenshot({ path: join(OUT, "editor-phone.png"), fullPage: true });
    await phone.close();
    await page.close();
  }, 60_000);

  it("measures the redraw for 20 control points at 8 levels", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    const ring = Array.from({ length: 20 }, (_, k) => {
      const t = (2 * Math.PI * k) / 20;
      const r = 3 + (k % 3) * 0.4;
      return [r * Math.cos(t), r * Math.sin(t)];
    });
    await open(page, `#${encodeURIComponent(JSON.stringify({ p: ring, c: true, s: "lian4", k: {}, l: 8 }))}`);
    for (const layer of ["levels", "comb"]) await page.check(`#layers input[data-layer="${layer}"]`);
    expect(await page.textContent("#count")).toBe("5,120 points at level 8");
    await page.locator('circle[data-index="0"]').focus();
    const samples: { total: number; compute: number; markup: number; dom: number; controls: number }[] = [];
    for (let i = 0; i < 60; i++) {
      await page.keyboard.press(i % 2 ? "ArrowLeft" : "ArrowRight");
      samples.push(
        await page.evaluate(() => {
          const probe = (
            window as unknown as { circlecut: Probe & { phases: { compute: number; markup: number; dom: number; controls: number } } }
          ).circlecut;
          return { total: probe.redrawMs, ...probe.phases };
        }),
      );
    }
    const median = (key: keyof (typeof samples)[number]) => samples.map((s) => s[key]).sort((a, b) => a - b)[samples.length >> 1];
    const report = {
      controlPoints: 20,
      levels: 8,
      outputPoints: 5120,
      layers: "control, intermediate levels, curve, comb",
      redraws: samples.length,
      medianMs: median("total"),
      maxMs: Math.max(...samples.map((s) => s.total)),
      medianComputeMs: median("compute"),
      medianMarkupMs: median("markup"),
      medianDomMs: median("dom"),
      medianControlsMs: median("controls"),
    };
    writeFileSync(join(OUT, "editor-redraw.json"), `${JSON.stringify(report, null, 1)}\n`);
    console.log(`redraw, 20 control points at 8 levels: ${JSON.stringify(report)}`);
    expect(Number.isFinite(report.medianMs)).toBe(true);
    await page.close();
  }, 60_000);

  it("opens from disk: the built page is one self-contained file", async () => {
    const html = readFileSync(join(DIST, "index.html"), "utf8");
    expect(html).not.toMatch(/<script[^>]+src=|<link[^>]+rel="stylesheet"/);
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    const problems: string[] = [];
    page.on("pageerror", (error) => problems.push(String(error)));
    page.on("console", (line) => {
      if (line.type() === "error") problems.push(line.text());
    });
    await page.goto(pathToFileURL(join(DIST, "index.html")).href);
    await page.waitForSelector("#canvas circle.handle");
    expect(problems).toEqual([]);
    // Styled: the stylesheet's layout (a column filling the window), not the browser's default margin.
    expect(await page.evaluate(() => getComputedStyle(document.body).display)).toBe("flex");
    expect(await page.textContent("#count")).toMatch(/points at level 6/);
    await page.close();
  }, 60_000);

  it("refuses levels whose output would pass the point limit, saying how many", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    const pentagon = [
      [0, 0],
      [4, 0],
      [5, 3],
      [2, 5],
      [-1, 3],
    ];
    await open(page, `#${encodeURIComponent(JSON.stringify({ p: pentagon, c: true, s: "lian3", k: {}, l: 8 }))}`);
    await page.locator("#levels").fill("10");
    expect(await page.textContent("#status")).toMatch(/level 10 would draw 295,245 points, over the editor's limit of 250,000/);
    expect((await drawing(page)).levels).toBe(8);
    await page.locator("#levels").fill("9");
    expect((await drawing(page)).levels).toBe(9);
    expect(await page.textContent("#count")).toBe("98,415 points at level 9");
    await page.close();
  }, 60_000);
});
