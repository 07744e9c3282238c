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
  painted: Record<string, number>;
  played: number[];
  handleRadius: number;
  drawing: () => { points: [number, number][]; closed: boolean; scheme: string; params: Record<string, number>; levels: number };
  view: () => { centre: [number, number]; scale: number; width: number; height: number };
  layers: () => Record<string, boolean>;
  toScreen: (p: [number, number]) => [number, number];
  toWorld: (p: [number, number]) => [number, number];
}

const drawing = (page: Page) => page.evaluate(() => (window as unknown as { circlecut: Probe }).circlecut.drawing());
const viewOf = (page: Page) => page.evaluate(() => (window as unknown as { circlecut: Probe }).circlecut.view());
const painted = (page: Page) => page.evaluate(() => (window as unknown as { circlecut: Probe }).circlecut.painted);
const screenOf = (page: Page, p: [number, number]) =>
  page.evaluate((q) => (window as unknown as { circlecut: Probe }).circlecut.toScreen(q), p);
const hashOf = (d: object) => `#${encodeURIComponent(JSON.stringify(d))}`;
const square: [number, number][] = [
  [0, 0],
  [4, 0],
  [4, 4],
  [0, 4],
];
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

/** The largest coordinate difference of two curves, relative to the larger's size. */
function relativeGap(a: number[][], b: number[][]): number {
  expect(a.length).toBe(b.length);
  const size = Math.max(...b.flat().map(Math.abs), 1e-300);
  return Math.max(0, ...a.map((p, i) => Math.max(Math.abs(p[0] - b[i][0]), Math.abs(p[1] - b[i][1])))) / size;
}

async function downloaded(page: Page, button: string): Promise<string> {
  const [download] = await Promise.all([page.waitForEvent("download"), page.click(button)]);
  return readFileSync((await download.path())!, "utf8");
}

/** The editor's curve export of its drawing, checked against the Python core's curve (to 1e-12). */
async function exportMatchesCore(page: Page): Promise<{ points: number[][]; closed: boolean }> {
  const state = await drawing(page);
  const exported = JSON.parse(await downloaded(page, "#export-json"));
  expect(relativeGap(exported.points, pythonCurve(state))).toBeLessThanOrEqual(1e-12);
  return exported;
}

/** The Python CLI run on a file, its output read back. */
function cli(args: string[]): string {
  return execFileSync(PYTHON, ["-m", "circlecut.cli", ...args], { stdio: ["ignore", "pipe", "pipe"] }).toString();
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
    expect((await painted(page)).curve).toBe(32);
    await page.uncheck("#closed");
    expect((await drawing(page)).closed).toBe(false);
    expect((await painted(page)).curve).toBe(32); // open, its ends kept: 2 · 2 · 2 · 4
    await page.click("#undo");
    expect((await drawing(page)).closed).toBe(true);
    expect((await painted(page)).curve).toBe(32);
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

  it("exports the curve equal to the Python core's, reopens a saved design, keeps the drawing in the address", async () => {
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

    // The design, opened again: into a cleared editor, by paste.
    const design = await downloaded(page, "#export-design");
    await page.click("#clear");
    await page.fill("#paste", design);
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
      expect(await page.getAttribute("#param-degree", "inputmode")).toBe("numeric");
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
    // The page fits its window: nothing below or beside it to scroll to (the sidebar scrolls itself).
    const extent = await page.evaluate(() => {
      const root = document.scrollingElement!;
      return { height: root.scrollHeight, width: root.scrollWidth };
    });
    expect(extent).toEqual({ height: 800, width: 1280 });
    // A first-run hint on the canvas, gone once the canvas is used, and not back on the next visit.
    const hint = page.locator("#first-hint");
    expect(await hint.isVisible()).toBe(true);
    expect(await hint.textContent()).toContain("Click to add a point");
    const box = (await page.locator("#canvas").boundingBox())!;
    await page.mouse.click(box.x + box.width * 0.1, box.y + box.height * 0.9);
    expect(await hint.isVisible()).toBe(false);
    await page.reload();
    await page.waitForSelector("#canvas circle.handle");
    expect(await hint.isVisible()).toBe(false);
    // The status line speaks of the drawing, not of the redraw's milliseconds (those are for ?debug).
    await expect.poll(() => page.locator("#status").textContent()).toMatch(/^\d+ control points · \d+ curve points$/);
    // lian4's own layer is listed while lian4 is drawn, and only then.
    const cut = page.locator('#layers input[data-layer="cut"]');
    expect(await cut.isVisible()).toBe(true);
    await page.selectOption("#scheme", "chaikin");
    expect(await cut.isVisible()).toBe(false);
    await page.selectOption("#scheme", "lian4");
    expect(await cut.isVisible()).toBe(true);
    const debug = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await debug.goto(`${base}?debug`);
    await debug.waitForSelector("#canvas circle.handle");
    await expect.poll(() => debug.locator("#status").textContent()).toMatch(/redraw \d+\.\d ms$/);
    await debug.close();
    await page.selectOption("#preset", "scalene_triangle");
    for (const layer of ["levels", "vertices", "comb"]) await page.check(`#layers input[data-layer="${layer}"]`);
    for (const layer of ["control", "incircle"]) expect(await page.locator(`#canvas [data-layer="${layer}"]`).count()).toBeGreaterThan(0);
    const layers = await painted(page);
    for (const layer of ["levels", "curve", "vertices", "comb"]) expect(layers[layer]).toBeGreaterThan(0);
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

  it("has one control set: every menu, field and button alike, every scheme's name whole in the menu", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await open(page);
    const looks = await page.evaluate(() =>
      [...document.querySelectorAll<HTMLElement>("#controls select, #controls input[type=text], #controls button, #controls label.file")]
        .filter((e) => e.offsetParent !== null)
        .map((e) => {
          const style = getComputedStyle(e);
          return {
            id: e.id || e.textContent,
            height: e.getBoundingClientRect().height,
            radius: style.borderTopLeftRadius,
            size: style.fontSize,
          };
        }),
    );
    expect(looks.length).toBeGreaterThan(10);
    for (const look of looks) expect({ ...look, id: "" }).toEqual({ ...looks[0], id: "" });
    // The menu names the schemes; each name fits the menu's width beside its arrow.
    const menu = await page.evaluate(() => {
      const select = document.querySelector<HTMLSelectElement>("#scheme")!;
      const style = getComputedStyle(select);
      const context = document.createElement("canvas").getContext("2d")!;
      context.font = `${style.fontWeight} ${style.fontSize} ${style.fontFamily}`;
      const room = select.clientWidth - Number.parseFloat(style.paddingLeft) - Number.parseFloat(style.paddingRight);
      return [...select.options].map((o) => ({ text: o.text, value: o.value, fits: context.measureText(o.text).width <= room }));
    });
    expect(menu.map((o) => o.value)).toEqual(SCHEMES.map((s) => s.name));
    for (const option of menu) expect(option).toEqual({ text: option.value, value: option.value, fits: true });
    // The chosen scheme's summary is the line under the menu.
    for (const name of ["lian4", "chaikin", "incircle_spline"]) {
      await page.selectOption("#scheme", name);
      expect(await page.locator("#scheme-summary").textContent()).toBe(SCHEMES.find((s) => s.name === name)!.summary);
    }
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
    const samples: { total: number; compute: number; paint: number; overlay: number; controls: number }[] = [];
    for (let i = 0; i < 60; i++) {
      await page.keyboard.press(i % 2 ? "ArrowLeft" : "ArrowRight");
      samples.push(
        await page.evaluate(() => {
          const probe = (
            window as unknown as { circlecut: Probe & { phases: { compute: number; paint: number; overlay: number; controls: number } } }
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
      medianPaintMs: median("paint"),
      medianOverlayMs: median("overlay"),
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

  it("zooms about the cursor, pans by the middle button and by Space, fits, and keeps the view in the address", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await open(page, hashOf({ p: square, c: true, s: "lian4", k: {}, l: 4 }));
    const box = (await page.locator("#canvas").boundingBox())!;
    // The drawing point under the cursor stays under it while the wheel zooms.
    const under = await screenOf(page, [4, 4]);
    const before = await viewOf(page);
    await page.mouse.move(box.x + under[0], box.y + under[1]);
    await page.mouse.wheel(0, -300);
    await page.waitForFunction((s) => (window as unknown as { circlecut: Probe }).circlecut.view().scale > s * 1.2, before.scale);
    const zoomed = await viewOf(page);
    const still = await screenOf(page, [4, 4]);
    expect(Math.hypot(still[0] - under[0], still[1] - under[1])).toBeLessThan(0.5);
    expect(zoomed.scale / before.scale).toBeCloseTo(Math.exp(300 * 0.0015), 2);

    // Pan with the middle button: the drawing follows the pointer, no point is added.
    const corner = await screenOf(page, [0, 0]);
    await page.mouse.move(box.x + 300, box.y + 300);
    await page.mouse.down({ button: "middle" });
    await page.mouse.move(box.x + 350, box.y + 280, { steps: 3 });
    await page.mouse.up({ button: "middle" });
    const moved = await screenOf(page, [0, 0]);
    expect(moved[0] - corner[0]).toBeCloseTo(50, 0);
    expect(moved[1] - corner[1]).toBeCloseTo(-20, 0);
    expect(await count(page)).toBe(4);

    // Pan with Space held and the left button.
    await page.locator("#canvas").focus();
    await page.keyboard.down(" ");
    await page.mouse.move(box.x + 300, box.y + 300);
    await page.mouse.down();
    await page.mouse.move(box.x + 260, box.y + 330, { steps: 3 });
    await page.mouse.up();
    await page.keyboard.up(" ");
    const again = await screenOf(page, [0, 0]);
    expect(again[0] - moved[0]).toBeCloseTo(-40, 0);
    expect(again[1] - moved[1]).toBeCloseTo(30, 0);
    expect(await count(page)).toBe(4);

    // The view is in the address (a moment after it stops moving): a new page opens on the same view.
    await page.waitForFunction(() => decodeURIComponent(location.hash).includes('"v":'));
    const shared = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await shared.goto(page.url());
    await shared.waitForSelector("#canvas circle.handle");
    const there = await screenOf(shared, [0, 0]);
    expect(Math.hypot(there[0] - again[0], there[1] - again[1])).toBeLessThan(1);
    await shared.close();

    // F fits the drawing: every point in view, the margin as on opening.
    await page.keyboard.press("f");
    const fitted = await viewOf(page);
    expect(fitted.scale).toBeCloseTo(before.scale, 6);
    expect(fitted.centre).toEqual([2, 2]);
    await page.mouse.wheel(0, 500);
    await page.click("#fit");
    expect((await viewOf(page)).scale).toBeCloseTo(before.scale, 6);
    await page.close();
  }, 60_000);

  it("pinches with two fingers on a phone: zooms about their middle and pans, adds no point", async () => {
    const phone = await browser.newPage({ viewport: { width: 390, height: 844 }, isMobile: true, hasTouch: true });
    await open(phone, hashOf({ p: square, c: true, s: "lian4", k: {}, l: 4 }));
    const before = await viewOf(phone);
    const middleWorld = await phone.evaluate(() => {
      const w = window as unknown as { circlecut: Probe };
      return w.circlecut.toWorld([150, 200]);
    });
    // Two fingers 100 px apart about (150, 200) spread to 200 px apart about (170, 220).
    await phone.evaluate(() => {
      const canvas = document.getElementById("canvas")!;
      const box = canvas.getBoundingClientRect();
      const send = (type: string, id: number, x: number, y: number) =>
        canvas.dispatchEvent(
          new PointerEvent(type, {
            pointerId: id,
            pointerType: "touch",
            clientX: box.left + x,
            clientY: box.top + y,
            bubbles: true,
            isPrimary: id === 1,
          }),
        );
      send("pointerdown", 1, 100, 200);
      send("pointerdown", 2, 200, 200);
      send("pointermove", 1, 70, 220);
      send("pointermove", 2, 270, 220);
      send("pointerup", 1, 70, 220);
      send("pointerup", 2, 270, 220);
    });
    await phone.waitForTimeout(50);
    const after = await viewOf(phone);
    expect(after.scale / before.scale).toBeCloseTo(2, 6);
    const there = await screenOf(phone, middleWorld);
    expect(there[0]).toBeCloseTo(170, 6);
    expect(there[1]).toBeCloseTo(220, 6);
    expect(await count(phone)).toBe(4);
    await phone.close();
  }, 60_000);

  it("edits like a path tool: a click goes into the nearest edge of a closed curve, at the nearer end of an open one", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await open(page, hashOf({ p: square, c: true, s: "chaikin", k: {}, l: 3 }));
    // Outside the square beside its right edge: the point goes between (4, 0) and (4, 4), not after (0, 4).
    let at = await screenOf(page, [5, 2]);
    await clickAt(page, at[0], at[1]);
    const points = (await drawing(page)).points;
    expect(points.length).toBe(5);
    expect([points[0], points[1], points[3], points[4]]).toEqual([square[0], square[1], square[2], square[3]]);
    expect(Math.hypot(points[2][0] - 5, points[2][1] - 2)).toBeLessThan(0.05);
    expect(await page.getAttribute('circle[data-index="2"]', "class")).toContain("selected");
    // Escape deselects; so does a click away from the drawing.
    await page.keyboard.press("Escape");
    expect(await page.locator("circle.handle.selected").count()).toBe(0);
    await page.locator('circle[data-index="0"]').click();
    expect(await page.locator("circle.handle.selected").count()).toBe(1);
    await page.click("header h1");
    expect(await page.locator("circle.handle.selected").count()).toBe(0);
    // A control is no click away: Delete point removes the selected point.
    await page.locator('circle[data-index="2"]').click();
    await page.click("#delete");
    expect(await count(page)).toBe(4);
    await page.click("#undo");
    expect(await count(page)).toBe(5);

    // Open: the click nearer the first point goes before it.
    await page.uncheck("#closed");
    at = await screenOf(page, [-0.3, -0.2]);
    await clickAt(page, at[0], at[1]);
    const open_ = (await drawing(page)).points;
    expect(open_.length).toBe(6);
    expect(Math.hypot(open_[0][0] + 0.3, open_[0][1] + 0.2)).toBeLessThan(0.05);
    expect(open_[1]).toEqual([0, 0]);
    await page.close();
  }, 60_000);

  it("adds a point from the keyboard, keeps the focus on it, takes numeric x and y, shows the cursor, snaps to the grid", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    const triangle = [
      [0, 0],
      [4, 0],
      [1, 3],
    ];
    await open(page, hashOf({ p: triangle, c: true, s: "lian4", k: {}, l: 4 }));
    await page.locator('circle[data-index="1"]').focus();
    await page.keyboard.press("a");
    let state = await drawing(page);
    expect(state.points.length).toBe(4);
    expect(state.points[2]).toEqual([2.5, 1.5]); // halfway along the edge after the selected point
    expect(await page.evaluate(() => document.activeElement?.getAttribute("data-index"))).toBe("2");
    // The arrows move the point that has the focus, and it keeps it.
    await page.keyboard.press("ArrowUp");
    expect(await page.evaluate(() => document.activeElement?.getAttribute("data-index"))).toBe("2");
    expect((await drawing(page)).points[2][1]).toBeGreaterThan(1.5);
    // Exact coordinates by number.
    await page.fill("#point-x", "2.125");
    await page.locator("#point-x").press("Enter");
    await page.fill("#point-y", "-0.75");
    await page.locator("#point-y").press("Enter");
    expect((await drawing(page)).points[2]).toEqual([2.125, -0.75]);
    await page.fill("#point-y", "abc");
    await page.locator("#point-y").press("Enter");
    expect(await page.textContent("#point-note")).toContain("y must be a finite number");
    expect((await drawing(page)).points[2]).toEqual([2.125, -0.75]);
    // Delete: the point that takes its place keeps the focus, so Delete again goes on.
    await page.locator('circle[data-index="2"]').focus();
    await page.keyboard.press("Delete");
    expect(await count(page)).toBe(3);
    expect(await page.evaluate(() => document.activeElement?.getAttribute("data-index"))).toBe("2");

    // The cursor readout, in drawing units.
    const p = await screenOf(page, [1, 1]);
    const box = (await page.locator("#canvas").boundingBox())!;
    await page.mouse.move(box.x + p[0], box.y + p[1]);
    expect(await page.textContent("#cursor")).toMatch(/^x 1\.0\d*, y 1\.0\d*$|^x 0\.99\d*, y (1\.0|0\.99)\d*$/);

    // A grid with snapping: a click lands on a grid node.
    await page.check('#layers input[data-layer="grid"]');
    await page.check("#snap");
    expect((await painted(page)).grid).toBeGreaterThan(10);
    const step = Number((await page.textContent("#grid-step"))!.match(/step ([\d.e-]+)/)![1]);
    const q = await screenOf(page, [2.03, -0.37]);
    await clickAt(page, q[0], q[1]);
    state = await drawing(page);
    const added = state.points.find((r) => !triangle.some((t) => t[0] === r[0] && t[1] === r[1]))!;
    for (const c of added) expect(Math.abs(c / step - Math.round(c / step))).toBeLessThan(1e-9);
    expect(Math.hypot(added[0] - 2.03, added[1] + 0.37)).toBeLessThanOrEqual(step);
    // From the keyboard with nothing selected: a point at the middle of the view.
    await page.keyboard.press("Escape");
    await page.keyboard.press("a");
    expect(await count(page)).toBe(state.points.length + 1);
    await page.close();

    // Sixty presses of Add point spread the points along the curve: no two closer than a sixtieth
    // of the shortest first edge's worth (they used to halve one edge over and over).
    const spread = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await open(spread, hashOf({ p: triangle, c: true, s: "lian4", k: {}, l: 4 }));
    for (let i = 0; i < 60; i++) await spread.click("#add");
    const points = (await drawing(spread)).points;
    expect(points.length).toBe(63);
    const gaps = points.map((q, i) => {
      const r = points[(i + 1) % points.length];
      return Math.hypot(r[0] - q[0], r[1] - q[1]);
    });
    expect(Math.min(...gaps)).toBeGreaterThan(0.05);
    await spread.close();
  }, 60_000);

  it("marks an invalid parameter on its field with the value in use; empty is not zero; each scheme keeps its own", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await open(page);
    await page.selectOption("#scheme", "lian4");
    await page.fill("#param-kappa", "0.8");
    await page.locator("#param-kappa").press("Enter");
    expect((await drawing(page)).params.kappa).toBe(0.8);
    await page.fill("#param-kappa", "-2");
    await page.locator("#param-kappa").press("Enter");
    expect(await page.getAttribute("#param-kappa", "aria-invalid")).toBe("true");
    expect(await page.inputValue("#param-kappa")).toBe("-2"); // the text stays, to be corrected
    expect(await page.textContent("#note-kappa")).toMatch(/kappa = -2.*: using κ = 0\.8$/);
    expect((await drawing(page)).params.kappa).toBe(0.8);
    await page.fill("#param-kappa", "");
    await page.locator("#param-kappa").press("Enter");
    expect(await page.textContent("#note-kappa")).toBe("empty: using κ = 0.8");
    expect((await drawing(page)).params.kappa).toBe(0.8);
    await page.fill("#param-kappa", "1.2");
    await page.locator("#param-kappa").press("Enter");
    expect(await page.getAttribute("#param-kappa", "aria-invalid")).toBe("false");
    expect(await page.textContent("#note-kappa")).toBe("");
    // Another scheme and back: κ = 1.2 comes back with lian4.
    await page.selectOption("#scheme", "lian3");
    await page.fill("#param-w", "0.15");
    await page.locator("#param-w").press("Enter");
    await page.selectOption("#scheme", "lian4");
    expect((await drawing(page)).params.kappa).toBe(1.2);
    expect(await page.inputValue("#param-kappa")).toBe("1.2");
    await page.selectOption("#scheme", "lian3");
    expect((await drawing(page)).params.w).toBe(0.15);
    await page.close();
  }, 60_000);

  it("reproduces a saved design with the Python CLI to 1e-12, and the CLI's options override it", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await open(page);
    await page.selectOption("#preset", "irregular_star");
    await page.selectOption("#scheme", "lian4");
    await page.fill("#param-kappa", "0.85");
    await page.locator("#param-kappa").press("Enter");
    await page.locator("#levels").fill("6");
    const design = await downloaded(page, "#export-design");
    const curve = JSON.parse(await downloaded(page, "#export-json"));
    const folder = mkdtempSync(join(tmpdir(), "circlecut-design-"));
    try {
      writeFileSync(join(folder, "design.json"), design);
      cli(["smooth", join(folder, "design.json"), "-o", join(folder, "out.json"), "-q"]);
      const smoothed = JSON.parse(readFileSync(join(folder, "out.json"), "utf8"));
      expect(smoothed.closed).toBe(true);
      expect(relativeGap(smoothed.points, curve.points)).toBeLessThanOrEqual(1e-12);
      expect(smoothed.design).toBeUndefined(); // the output is a curve, not a design to smooth again
      // Options on the command line win over the design's settings.
      cli(["smooth", join(folder, "design.json"), "-o", join(folder, "two.json"), "-q", "--levels", "2"]);
      const two = JSON.parse(readFileSync(join(folder, "two.json"), "utf8"));
      const d = await drawing(page);
      expect(relativeGap(two.points, pythonCurve({ ...d, levels: 2 }))).toBeLessThanOrEqual(1e-12);
    } finally {
      rmSync(folder, { recursive: true, force: true });
    }
    await page.close();
  }, 60_000);

  it("exports SVG in drawing units equal to the core's points, and DXF the CLI reads back", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await open(page);
    await page.selectOption("#preset", "irregular_star");
    await page.selectOption("#scheme", "lian4");
    await page.locator("#levels").fill("4");
    const d = await drawing(page);
    const reference = pythonCurve(d);
    const svg = await downloaded(page, "#export-svg");
    writeFileSync(join(OUT, "editor-export.svg"), svg);
    expect(svg).toMatch(/<svg [^>]*viewBox="[-\d.e ]+"/);
    expect(svg).toContain('<g transform="scale(1 -1)">');
    const data = svg.match(/<path class="curve" d="([^"]*)"/)![1];
    const numbers = data.match(/-?[\d.]+(?:e[-+]?\d+)?/g)!.map(Number);
    const points = Array.from({ length: numbers.length / 2 }, (_, i) => [numbers[2 * i], numbers[2 * i + 1]]);
    expect(relativeGap(points, reference)).toBeLessThanOrEqual(1e-12);

    const folder = mkdtempSync(join(tmpdir(), "circlecut-dxf-"));
    try {
      writeFileSync(join(folder, "curve.dxf"), await downloaded(page, "#export-dxf"));
      // The CLI reads the DXF (with ezdxf) and writes its curve as JSON at level 0: the same points.
      cli(["smooth", join(folder, "curve.dxf"), "-o", join(folder, "back.json"), "--levels", "0", "-q"]);
      const back = JSON.parse(readFileSync(join(folder, "back.json"), "utf8"));
      const curve = Array.isArray(back) ? back[0] : back;
      expect(curve.closed).toBe(true);
      expect(relativeGap(curve.points, reference)).toBe(0);
    } finally {
      rmSync(folder, { recursive: true, force: true });
    }
    await page.close();
  }, 60_000);

  it("opens dropped files: the exported SVG as its design, GeoJSON, an SVG path from elsewhere", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await open(page);
    await page.selectOption("#preset", "irregular_star");
    await page.selectOption("#scheme", "quintic");
    await page.locator("#levels").fill("3");
    const state = await drawing(page);
    const svg = await downloaded(page, "#export-svg");
    const drop = async (name: string, type: string, text: string) => {
      const transfer = await page.evaluateHandle(
        ([n, t, body]) => {
          const data = new DataTransfer();
          data.items.add(new File([body], n, { type: t }));
          return data;
        },
        [name, type, text],
      );
      await page.dispatchEvent("#stage", "dragover", { dataTransfer: transfer });
      await page.dispatchEvent("#stage", "drop", { dataTransfer: transfer });
      await page.waitForFunction((n) => document.querySelector("#status")?.textContent?.includes(n), name);
    };
    await page.click("#clear");
    await drop("circlecut.svg", "image/svg+xml", svg);
    expect(await drawing(page)).toEqual(state);

    await drop(
      "field.geojson",
      "application/geo+json",
      JSON.stringify({
        type: "FeatureCollection",
        features: [
          {
            type: "Feature",
            properties: {},
            geometry: {
              type: "Polygon",
              coordinates: [
                [
                  [0, 0],
                  [3, 0],
                  [3, 2],
                  [0, 2],
                  [0, 0],
                ],
              ],
            },
          },
        ],
      }),
    );
    expect((await drawing(page)).points).toEqual([
      [0, 0],
      [3, 0],
      [3, 2],
      [0, 2],
    ]);
    expect((await drawing(page)).closed).toBe(true);

    // Someone else's SVG: y runs down there, so it is turned up here; curved segments count by their end points.
    await drop("icon.svg", "image/svg+xml", '<svg xmlns="http://www.w3.org/2000/svg"><path d="M1 1 L5 1 Q 6 3 5 5 L1 5 Z"/></svg>');
    expect((await drawing(page)).points).toEqual([
      [1, -1],
      [5, -1],
      [5, -5],
      [1, -5],
    ]);
    await drop(
      "bad.svg",
      "image/svg+xml",
      '<svg xmlns="http://www.w3.org/2000/svg"><g transform="rotate(30)"><path d="M0 0 L1 0 L0 1 Z"/></g></svg>',
    );
    expect(await page.textContent("#status")).toContain('the transform "rotate(30)" is not read');
    await page.close();
  }, 60_000);

  it("plays through the levels, and shows lian4's circle and cuts at the selected point's edge", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    const pentagon = [
      [0, 0],
      [4, -1],
      [5, 3],
      [2, 5],
      [-1, 3],
    ];
    await open(page, hashOf({ p: pentagon, c: true, s: "lian4", k: {}, l: 3 }));
    await page.click("#play");
    expect(await page.textContent("#play")).toBe("Stop");
    await page.waitForFunction(() => document.querySelector("#play")?.textContent === "Play levels", null, { timeout: 10_000 });
    expect(await page.evaluate(() => (window as unknown as { circlecut: Probe }).circlecut.played)).toEqual([0, 1, 2, 3]);
    expect((await painted(page)).curve).toBe(40); // back at level 3

    await page.locator('circle[data-index="1"]').focus();
    const circle = page.locator("circle.cut-circle");
    expect(await circle.count()).toBe(1);
    expect(await page.locator("circle.cut-point").count()).toBe(2);
    // The cut points are the two points level 1 puts on the edge from point 1 to point 2.
    const level1 = pythonCurve({ ...(await drawing(page)), levels: 1 });
    for (const i of [0, 1]) {
      const [x, y] = await screenOf(page, level1[2 + i] as [number, number]);
      const cut = page.locator(`circle.cut-point[data-cut="${i}"]`);
      expect(Number(await cut.getAttribute("cx")) / 10).toBeCloseTo(x, 0);
      expect(Number(await cut.getAttribute("cy")) / 10).toBeCloseTo(y, 0);
    }
    await page.screenshot({ path: join(OUT, "editor-corner-circle.png") });
    await page.close();
  }, 60_000);

  it("stays readable when dense: small handles, a robust comb, levels in colours of 3:1, layers in the address", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    const ring = Array.from({ length: 200 }, (_, k) => {
      const t = (2 * Math.PI * k) / 200;
      const r = 3 + 0.4 * Math.sin(7 * t) + (k === 50 ? 0.6 : 0);
      return [r * Math.cos(t), r * Math.sin(t)];
    });
    await open(page, hashOf({ p: ring, c: true, s: "lian4", k: {}, l: 4 }));
    const radius = await page.evaluate(() => (window as unknown as { circlecut: Probe }).circlecut.handleRadius);
    expect(radius).toBeLessThan(6);
    expect(Number(await page.getAttribute('circle[data-index="10"]', "r"))).toBe(radius);
    for (const layer of ["levels", "comb"]) await page.check(`#layers input[data-layer="${layer}"]`);
    const swatches = await page.$$eval("#legend li", (items) =>
      items.map((li) => getComputedStyle(li).getPropertyValue("--swatch").trim()),
    );
    expect(swatches.length).toBe(3);
    const { contrast } = await import("../src/editor/geometry.js");
    for (const colour of swatches) expect(contrast(colour, "#ffffff")).toBeGreaterThanOrEqual(3);
    expect(new Set(swatches).size).toBe(3);
    // The comb's scale control is kept in the address with the layers.
    await page.locator("#comb-scale").fill("1");
    await page.waitForFunction(() => decodeURIComponent(location.hash).includes('"q":2'));
    const shared = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await shared.goto(page.url());
    await shared.waitForSelector("#canvas circle.handle");
    const layers = await shared.evaluate(() => (window as unknown as { circlecut: Probe }).circlecut.layers());
    expect(layers.levels && layers.comb).toBe(true);
    expect(await shared.inputValue("#comb-scale")).toBe("1");
    await shared.screenshot({ path: join(OUT, "editor-dense.png") });
    await shared.close();
    await page.close();
  }, 60_000);

  it("measures input to painted frame while dragging, 200 control points, lian4 at level 8", async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    const ring = Array.from({ length: 200 }, (_, k) => {
      const t = (2 * Math.PI * k) / 200;
      const r = 3 + 0.3 * Math.sin(5 * t);
      return [r * Math.cos(t), r * Math.sin(t)];
    });
    await open(page, hashOf({ p: ring, c: true, s: "lian4", k: {}, l: 8, y: ["control", "curve"] }));
    expect(await page.textContent("#count")).toBe("51,200 points at level 8");
    // Each pointer event's time to the frame painted after it: a task queued from the next animation
    // frame runs once that frame is drawn.
    await page.evaluate(() => {
      const w = window as unknown as {
        latencies: number[];
        phases: Record<string, number>[];
        circlecut: { phases: Record<string, number> };
      };
      w.latencies = [];
      w.phases = [];
      window.addEventListener(
        "pointermove",
        (event) => {
          const start = event.timeStamp;
          requestAnimationFrame(() =>
            setTimeout(() => {
              w.latencies.push(performance.now() - start);
              w.phases.push({ ...w.circlecut.phases });
            }, 0),
          );
        },
        { capture: true },
      );
    });
    const measure = async () => {
      await page.evaluate(() => {
        (window as unknown as { latencies: number[] }).latencies = [];
        (window as unknown as { phases: unknown[] }).phases = [];
      });
      const handle = page.locator('circle[data-index="0"]');
      const at = (await handle.boundingBox())!;
      const [x, y] = [at.x + at.width / 2, at.y + at.height / 2];
      await page.mouse.move(x, y);
      await page.mouse.down();
      // Out and back, so that every drag starts where the last one did.
      for (let i = 1; i <= 40; i++) await page.mouse.move(x - 40 * Math.sin((Math.PI * i) / 40), y + Math.sin(i / 4) * 20);
      await page.mouse.up();
      await page.waitForTimeout(100);
      const { latencies, phases } = await page.evaluate(() => {
        const w = window as unknown as { latencies: number[]; phases: Record<string, number>[] };
        return { latencies: w.latencies.slice(1), phases: w.phases.slice(1) };
      });
      const median = (values: number[]) => [...values].sort((a, b) => a - b)[values.length >> 1];
      const sorted = [...latencies].sort((a, b) => a - b);
      const phase = (name: string) => median(phases.map((p) => p[name]));
      return {
        moves: latencies.length,
        medianMs: median(latencies),
        p90Ms: sorted[Math.floor(sorted.length * 0.9)],
        medianRedrawMs: { compute: phase("compute"), paint: phase("paint"), overlay: phase("overlay"), controls: phase("controls") },
      };
    };
    // Three drags each, the median of their medians reported: the machine's speed drifts from drag to drag.
    const repeated = async () => {
      const drags = [await measure(), await measure(), await measure()];
      const medians = drags.map((d) => d.medianMs).sort((a, b) => a - b);
      return { ...drags[drags.findIndex((d) => d.medianMs === medians[1])], dragMedians: drags.map((d) => d.medianMs) };
    };
    const plain = await repeated();
    for (const layer of ["levels", "comb"]) await page.check(`#layers input[data-layer="${layer}"]`);
    const dense = await repeated();
    const report = {
      controlPoints: 200,
      levels: 8,
      outputPoints: 51200,
      curveAndControl: { ...plain, targetMs: 33 },
      withCombAndLevels: { ...dense, targetMs: 60 },
    };
    writeFileSync(join(OUT, "editor-frame.json"), `${JSON.stringify(report, null, 1)}\n`);
    console.log(`input to painted frame, 200 control points, lian4 level 8: ${JSON.stringify(report)}`);
    expect(plain.moves).toBeGreaterThan(20);
    expect(dense.moves).toBeGreaterThan(20);
    await page.close();
  }, 120_000);
});
