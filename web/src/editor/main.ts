/** The editor page: the view (zoom, pan, fit), path-tool editing, scheme controls and their fields,
 * layers, the level animation, files and drag-and-drop, the address. */
import { type Params, type Point, Scheme, schemes } from "../index.js";
import presets from "../presets.json" with { type: "json" };
import {
  compute,
  DEFAULT_LAYERS,
  fitView,
  type Layers,
  overlayMarkup,
  paintCanvas,
  type Result,
  toScreen,
  toWorld,
  type View,
} from "./draw.js";
import { exportCurveJson, exportDxf, exportSvg, importDrawing } from "./files.js";
import { gridStep, handleRadius, insertionIndex, LEVEL_COLOURS, lian4Cut, snap } from "./geometry.js";
import { checked, DEFAULT_DRAWING, type Drawing, type Extras, History, MAX_LEVELS, readHash, toDesign, toHash } from "./state.js";

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const stage = $("stage");
const canvas = $("canvas") as unknown as SVGSVGElement;
const paper = $<HTMLCanvasElement>("paint");
const status = $("status");
/** `?debug` in the address: the status line shows how long each redraw takes. */
const DEBUG = new URLSearchParams(location.search).has("debug");
const schemeSelect = $<HTMLSelectElement>("scheme");
const paramsBox = $("params");
const levelsInput = $<HTMLInputElement>("levels");
const closedInput = $<HTMLInputElement>("closed");
const countOutput = $("count");
const pointX = $<HTMLInputElement>("point-x");
const pointY = $<HTMLInputElement>("point-y");
const snapInput = $<HTMLInputElement>("snap");
const combInput = $<HTMLInputElement>("comb-scale");
/** One formatter for every redraw: `toLocaleString` builds a new one each call. */
const THOUSANDS = new Intl.NumberFormat("en");
const ZOOM_STEP = 1.25;

let history: History;
let layers: Layers = { ...DEFAULT_LAYERS };
let view: View = fitView([], 800, 600);
let selected: number | null = null;
let drag: { index: number; moved: boolean } | null = null;
let pan: { from: Point; centre: Point } | null = null;
/** Fingers on the canvas, by pointer id: two of them pinch (zoom) and pan together. */
const touches = new Map<number, Point>();
let pinch: { distance: number; middle: Point; view: View } | null = null;
let spaceHeld = false;
/** While dragging, the drawing shown differs from the committed one. */
let live: Drawing;
let message: { text: string; error: boolean } | null = null;
/** Each scheme keeps the parameters last used with it. */
const kept: Record<string, Params> = {};
/** Parameter fields holding text that is not in use, with the reason. */
const invalid: Record<string, string> = {};
/** The level an animation shows, or null. */
let shown: number | null = null;
let player: number | undefined;
let focusWanted: number | null = null;

/** For the browser tests and the curious: the last redraw's duration and the current state. */
const probe = {
  redrawMs: 0,
  redraws: 0,
  phases: { compute: 0, paint: 0, overlay: 0, controls: 0 },
  painted: {} as Record<string, number>,
  played: [] as number[],
  handleRadius: 6,
  drawing: () => live,
  view: () => view,
  layers: () => layers,
  toScreen: (p: Point) => toScreen(view, p),
  toWorld: (p: Point) => toWorld(view, p),
};
(window as unknown as { circlecut: typeof probe }).circlecut = probe;

function say(text: string, error = false): void {
  message = { text, error };
}

function extras(): Extras {
  return {
    view: { centre: view.centre, span: Math.min(view.width, view.height) / view.scale },
    layers: (Object.keys(layers) as (keyof Layers)[]).filter((name) => layers[name]),
    comb: combScale(),
  };
}

let addressTimer: number | undefined;
/** The address follows the drawing at once, and the view a moment after it stops moving. */
function updateAddress(now = true): void {
  window.clearTimeout(addressTimer);
  if (now) window.history.replaceState(null, "", toHash(history.now, extras()));
  else addressTimer = window.setTimeout(() => updateAddress(true), 250);
}

/** The view the address asked for, applied once the canvas has a size; without one the drawing is fitted. */
let pendingView: Extras["view"];
let sized = false;

function load(): void {
  let initial = checked(DEFAULT_DRAWING);
  try {
    const read = readHash(location.hash);
    if (read) {
      initial = read.drawing;
      pendingView = read.extras.view;
      if (read.extras.layers) {
        for (const name of Object.keys(layers) as (keyof Layers)[]) layers[name] = read.extras.layers.includes(name);
      }
      if (read.extras.comb) combInput.value = String(Math.log2(read.extras.comb));
    }
  } catch (error) {
    say(`The address holds no valid drawing (${(error as Error).message}); starting afresh.`, true);
  }
  history = new History(initial);
  live = initial;
  kept[live.scheme] = live.params;
  // The menu names the schemes; the chosen one's summary is the line under it (a summary in
  // every option would be cut off at the sidebar's width).
  for (const info of schemes()) {
    const option = new Option(info.name, info.name);
    option.title = info.summary;
    schemeSelect.add(option);
  }
  for (const preset of presets.presets) $<HTMLSelectElement>("preset").add(new Option(preset.label, preset.name));
  levelsInput.max = String(MAX_LEVELS);
  resize();
  new ResizeObserver(() => resize()).observe(stage);
}

function resize(): void {
  const { width, height } = stage.getBoundingClientRect();
  if (width === 0 || height === 0) return;
  if (pendingView) {
    view = { centre: pendingView.centre, scale: Math.min(width, height) / pendingView.span, width, height };
    pendingView = undefined;
  } else if (!sized) view = fitView(live.points, width, height);
  else view = { ...view, width, height };
  sized = true;
  const ratio = window.devicePixelRatio || 1;
  paper.width = Math.round(width * ratio);
  paper.height = Math.round(height * ratio);
  canvas.setAttribute("viewBox", `0 0 ${width} ${height}`);
  render();
}

function fitDrawing(): void {
  view = fitView(live.points, view.width, view.height);
  updateAddress(false);
  requestRender();
}

function zoomAbout(screen: Point, factor: number): void {
  const at = toWorld(view, screen);
  const scale = Math.min(1e12, Math.max(1e-12, view.scale * factor));
  // The drawing point under the cursor stays under it.
  view = {
    ...view,
    scale,
    centre: [at[0] - (screen[0] - view.width / 2) / scale, at[1] + (screen[1] - view.height / 2) / scale],
  };
  updateAddress(false);
  requestRender();
}

/** Commits a new drawing: history, address, controls, picture. */
function commit(next: Drawing): void {
  history.commit(checked(next));
  live = history.now;
  kept[live.scheme] = live.params;
  updateAddress();
  render();
}

function tryCommit(next: Drawing): boolean {
  try {
    commit(checked(next));
    return true;
  } catch (error) {
    say((error as Error).message, true);
    render();
    return false;
  }
}

function paramLabel(name: string): string {
  return name === "kappa" ? "κ" : name === "eps" ? "ε" : name;
}

/** A parameter field's text read as a value, or the reason it is none; empty is no value, not zero. */
function readParam(name: string, text: string): { value: number } | { reason: string } {
  if (text.trim() === "") return { reason: "empty" };
  const value = Number(text);
  if (!Number.isFinite(value)) return { reason: `"${text}" is not a number` };
  try {
    Scheme.named(live.scheme, { ...live.params, [name]: value });
  } catch (error) {
    return { reason: (error as Error).message };
  }
  return { value };
}

function buildParams(): void {
  const info = schemes().find((s) => s.name === live.scheme)!;
  const wanted = info.params.map((p) => p.name).join(",");
  if (paramsBox.dataset.for === `${info.name}:${wanted}`) return;
  paramsBox.dataset.for = `${info.name}:${wanted}`;
  for (const name of Object.keys(invalid)) delete invalid[name];
  $("scheme-summary").textContent = info.summary;
  $("caveats").replaceChildren(
    ...info.caveats.map((caveat) => {
      const item = document.createElement("li");
      item.textContent = caveat;
      return item;
    }),
  );
  paramsBox.replaceChildren(
    ...info.params.map((p) => {
      const label = document.createElement("label");
      label.className = "param";
      label.title = p.doc;
      const input = document.createElement("input");
      input.type = "text";
      input.inputMode = p.range.integer ? "numeric" : "decimal";
      input.id = `param-${p.name}`;
      input.dataset.param = p.name;
      input.dataset.step = p.range.integer ? "1" : "any";
      input.setAttribute("aria-describedby", `note-${p.name}`);
      const note = document.createElement("span");
      note.className = "note";
      note.id = `note-${p.name}`;
      input.addEventListener("change", () => {
        const read = readParam(p.name, input.value);
        if ("reason" in read) {
          invalid[p.name] = read.reason;
          say(`${paramLabel(p.name)}: ${read.reason}; ${paramLabel(p.name)} = ${live.params[p.name]} is in use`, true);
          render();
          return;
        }
        delete invalid[p.name];
        tryCommit({ ...live, params: { ...live.params, [p.name]: read.value } });
      });
      const symbol = paramLabel(p.name);
      const range = document.createElement("span");
      range.className = "range-text";
      range.textContent = p.range.text;
      label.append(symbol === p.name ? symbol : `${symbol} (${p.name})`, range, input, note);
      return label;
    }),
  );
}

function syncControls(): void {
  schemeSelect.value = live.scheme;
  levelsInput.value = String(live.levels);
  $("levels-value").textContent = shown === null ? String(live.levels) : `${shown} of ${live.levels}`;
  closedInput.checked = live.closed;
  for (const box of document.querySelectorAll<HTMLInputElement>("#layers input[data-layer]")) {
    box.checked = layers[box.dataset.layer as keyof Layers];
    // A layer of one scheme is listed only while that scheme is drawn.
    const only = box.dataset.scheme;
    (box.parentElement as HTMLElement).hidden = only !== undefined && only !== live.scheme;
  }
  buildParams();
  for (const input of paramsBox.querySelectorAll<HTMLInputElement>("input")) {
    const name = input.dataset.param!;
    const reason = invalid[name];
    if (document.activeElement !== input && reason === undefined) input.value = String(live.params[name]);
    input.setAttribute("aria-invalid", reason === undefined ? "false" : "true");
    input.classList.toggle("invalid", reason !== undefined);
    const note = $(`note-${name}`);
    const text = reason === undefined ? "" : `${reason}: using ${paramLabel(name)} = ${live.params[name]}`;
    if (note.textContent !== text) note.textContent = text;
  }
  $<HTMLButtonElement>("undo").disabled = !history.canUndo;
  $<HTMLButtonElement>("redo").disabled = !history.canRedo;
  $<HTMLButtonElement>("delete").disabled = selected === null;
  $("play").textContent = shown === null ? "Play levels" : "Stop";
  const point = selected === null ? null : live.points[selected];
  $("point-index").textContent = selected === null ? "(none)" : String(selected);
  for (const [input, value] of [
    [pointX, point?.[0]],
    [pointY, point?.[1]],
  ] as const) {
    input.disabled = point === null || point === undefined;
    if (document.activeElement !== input) input.value = value === undefined ? "" : String(value);
  }
  $("grid-step").textContent = layers.grid ? `(step ${gridStep(view.scale)})` : "";
  const legend = $("legend");
  const wanted = layers.levels ? Math.max(0, live.levels - 1) : 0;
  if (legend.childElementCount !== wanted) {
    legend.replaceChildren(
      ...Array.from({ length: wanted }, (_, i) => {
        const item = document.createElement("li");
        item.style.setProperty("--swatch", LEVEL_COLOURS[i % LEVEL_COLOURS.length]);
        item.textContent = `level ${i + 1}`;
        return item;
      }),
    );
  }
}

const SVG = "http://www.w3.org/2000/svg";
const picture = document.createElementNS(SVG, "g");
const edgeLayer = document.createElementNS(SVG, "g");
const handleLayer = document.createElementNS(SVG, "g");
canvas.append(picture, edgeLayer, handleLayer);
// Opaque: the page need not blend it with what lies under it.
const pen = paper.getContext("2d", { alpha: false })!;

/** Keeps `layer` holding `count` elements of this tag, reusing them (and so focus) between redraws. */
function pool(layer: SVGGElement, count: number, tag: string, init: (e: SVGElement, i: number) => void): SVGElement[] {
  while (layer.childElementCount > count) layer.lastElementChild!.remove();
  while (layer.childElementCount < count) {
    const element = document.createElementNS(SVG, tag);
    init(element, layer.childElementCount);
    layer.append(element);
  }
  return Array.from(layer.children) as SVGElement[];
}

/** Sets an attribute only when it changes: a drag moves one handle, and the other 199 stay untouched. */
function update(element: Element, name: string, value: string): void {
  if (element.getAttribute(name) !== value) element.setAttribute(name, value);
}

/** The last computation, kept while only the view or the layers change. */
let cache: { drawing: Drawing; withLevels: boolean; result: Result } | null = null;

function current(): Drawing {
  return shown === null ? live : { ...live, levels: shown };
}

function computed(d: Drawing): Result {
  if (!cache || cache.drawing !== d || cache.withLevels !== layers.levels)
    cache = { drawing: d, withLevels: layers.levels, result: compute(d, layers.levels) };
  return cache.result;
}

let frame = 0;
/** Redraws once per frame however many pointer events arrive in it. */
function requestRender(): void {
  if (!frame) frame = requestAnimationFrame(() => render());
}

function render(): void {
  if (frame) cancelAnimationFrame(frame);
  frame = 0;
  const start = performance.now();
  const d = current();
  const result = computed(d);
  const t1 = performance.now();
  const ratio = window.devicePixelRatio || 1;
  pen.setTransform(ratio, 0, 0, ratio, 0, 0);
  probe.painted = paintCanvas(pen, d, result, layers, view, { combScale: combScale(), gridStep: layers.grid ? gridStep(view.scale) : 0 });
  const t2 = performance.now();
  const cut =
    layers.cut && d.scheme === "lian4" && selected !== null && selected < d.points.length
      ? lian4Cut(d.points, d.closed, selected, d.params.kappa, d.params.eps)
      : null;
  picture.innerHTML = overlayMarkup(d, result, layers, view, cut);
  const n = live.points.length;
  const screen = live.points.map((p) => toScreen(view, p));
  const edgeCount = n < 2 ? 0 : live.closed ? n : n - 1;
  pool(edgeLayer, edgeCount, "line", (e, i) => {
    e.setAttribute("class", "edge-hit");
    e.setAttribute("data-edge", String(i));
  }).forEach((e, i) => {
    const [a, b] = [screen[i], screen[(i + 1) % n]];
    update(e, "x1", String(a[0]));
    update(e, "y1", String(a[1]));
    update(e, "x2", String(b[0]));
    update(e, "y2", String(b[1]));
  });
  const r = handleRadius(live.points, view.scale);
  probe.handleRadius = r;
  pool(handleLayer, n, "circle", (e, i) => {
    e.setAttribute("data-index", String(i));
    e.setAttribute("tabindex", "0");
    e.setAttribute("role", "button");
  }).forEach((e, i) => {
    const p = live.points[i];
    update(e, "class", i === selected ? "handle selected" : "handle");
    update(e, "r", String(i === selected ? r + 2 : r));
    update(e, "cx", String(screen[i][0]));
    update(e, "cy", String(screen[i][1]));
    update(e, "aria-label", `point ${i} at (${p[0].toPrecision(6)}, ${p[1].toPrecision(6)})`);
  });
  const t3 = performance.now();
  syncControls();
  if (focusWanted !== null) {
    (handleLayer.children[focusWanted] as SVGElement | undefined)?.focus();
    focusWanted = null;
  }
  const count = result.count === null ? "" : `${THOUSANDS.format(result.count)} points at level ${d.levels}`;
  if (countOutput.textContent !== count) countOutput.textContent = count;
  const end = performance.now();
  probe.phases = { compute: t1 - start, paint: t2 - t1, overlay: t3 - t2, controls: end - t3 };
  probe.redrawMs = end - start;
  probe.redraws += 1;
  if (message) {
    status.textContent = message.text;
    status.classList.toggle("error", message.error);
    message = null;
  } else if (result.error) {
    status.textContent = result.error;
    status.classList.add("error");
  } else if (!drag && !pan) {
    const points = `${live.points.length} control points · ${result.final.length} curve points`;
    status.textContent = DEBUG ? `${points} · redraw ${probe.redrawMs.toFixed(1)} ms` : points;
    status.classList.remove("error");
  }
}

function combScale(): number {
  return 2 ** Number(combInput.value);
}

function screenOf(event: { clientX: number; clientY: number }): Point {
  const box = canvas.getBoundingClientRect();
  return [event.clientX - box.left, event.clientY - box.top];
}

/** The drawing point under the pointer, on the grid when snapping. */
function pointer(event: PointerEvent): Point {
  const at = toWorld(view, screenOf(event));
  return snapInput.checked ? snap(at, gridStep(view.scale)) : at;
}

function select(index: number | null, focus = false): void {
  selected = index;
  if (focus && index !== null) focusWanted = index;
}

function deselect(): void {
  if (selected === null) return;
  const wasFocused = document.activeElement instanceof SVGElement && handleLayer.contains(document.activeElement);
  selected = null;
  if (wasFocused) canvas.focus();
  render();
}

function startPinch(): void {
  const [a, b] = [...touches.values()];
  pinch = { distance: Math.max(1, Math.hypot(a[0] - b[0], a[1] - b[1])), middle: [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2], view };
  if (drag) {
    // The first finger's point (or the one it added) goes back: two fingers move the view, not a point.
    drag = null;
    live = history.now;
    select(null);
  }
}

/** Two fingers: the drawing point under their middle stays under it, scaled by their spread. */
function movePinch(): void {
  if (!pinch) return;
  const [a, b] = [...touches.values()];
  const scale = Math.min(1e12, Math.max(1e-12, pinch.view.scale * (Math.hypot(a[0] - b[0], a[1] - b[1]) / pinch.distance)));
  const at = toWorld(pinch.view, pinch.middle);
  const middle: Point = [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2];
  view = { ...view, scale, centre: [at[0] - (middle[0] - view.width / 2) / scale, at[1] + (middle[1] - view.height / 2) / scale] };
  requestRender();
}

function endTouch(event: PointerEvent): void {
  if (!touches.delete(event.pointerId) || !pinch) return;
  if (touches.size < 2) {
    pinch = null;
    updateAddress(false);
  }
}

// The first-run hint stays until the canvas is first used, in this browser (remembered where the
// page may store anything: not always from disk).
const firstHint = $("first-hint");
const HINTED = "circlecut-hinted";
try {
  firstHint.hidden = localStorage.getItem(HINTED) === "1";
} catch {
  // storage refused: the hint shows until the canvas is used
}
function hideHint(): void {
  firstHint.hidden = true;
  try {
    localStorage.setItem(HINTED, "1");
  } catch {
    // storage refused: hidden for this visit only
  }
}
canvas.addEventListener("pointerdown", hideHint, { once: true });
canvas.addEventListener("keydown", hideHint, { once: true });

canvas.addEventListener("pointerdown", (event) => {
  stopPlaying();
  if (event.pointerType === "touch") {
    touches.set(event.pointerId, screenOf(event));
    if (touches.size === 2) {
      startPinch();
      render();
      event.preventDefault();
      return;
    }
    if (touches.size > 2) return;
  }
  if (event.button === 1 || (event.button === 0 && spaceHeld)) {
    pan = { from: screenOf(event), centre: view.centre };
    canvas.setPointerCapture(event.pointerId);
    canvas.classList.add("panning");
    event.preventDefault();
    return;
  }
  if (event.button !== 0) return;
  const target = event.target as Element;
  const at = pointer(event);
  const index = target.getAttribute("data-index");
  const edge = target.getAttribute("data-edge");
  let taken: number;
  if (index !== null) taken = Number(index);
  else {
    taken = edge !== null ? Number(edge) + 1 : insertionIndex(live.points, live.closed, at);
    live = { ...live, points: [...live.points.slice(0, taken), at, ...live.points.slice(taken)] };
  }
  select(taken);
  drag = { index: taken, moved: index === null };
  canvas.setPointerCapture(event.pointerId);
  render();
  if (index !== null) (target as SVGElement).focus();
  event.preventDefault();
});

canvas.addEventListener("pointermove", (event) => {
  if (event.pointerType === "touch" && touches.has(event.pointerId)) {
    touches.set(event.pointerId, screenOf(event));
    if (pinch) {
      movePinch();
      return;
    }
  }
  const at = pointer(event);
  $("cursor").textContent = `x ${at[0].toPrecision(6)}, y ${at[1].toPrecision(6)}`;
  if (pan) {
    const [sx, sy] = screenOf(event);
    view = { ...view, centre: [pan.centre[0] - (sx - pan.from[0]) / view.scale, pan.centre[1] + (sy - pan.from[1]) / view.scale] };
    requestRender();
    return;
  }
  if (!drag) return;
  const index = drag.index;
  live = { ...live, points: live.points.map((p, i) => (i === index ? at : p)) };
  drag.moved = true;
  requestRender();
});

canvas.addEventListener("pointercancel", (event) => endTouch(event));

canvas.addEventListener("pointerup", (event) => {
  const pinched = pinch !== null;
  endTouch(event);
  if (pinched) return;
  if (pan) {
    pan = null;
    canvas.classList.remove("panning");
    updateAddress(false);
    render();
    return;
  }
  if (!drag) return;
  const { moved, index } = drag;
  drag = null;
  if (moved) {
    focusWanted = index;
    if (!tryCommit(live)) live = history.now;
  } else render();
});

canvas.addEventListener("pointerleave", () => {
  $("cursor").textContent = "";
});

canvas.addEventListener(
  "wheel",
  (event) => {
    event.preventDefault();
    const amount = event.deltaMode === 1 ? event.deltaY * 16 : event.deltaY;
    zoomAbout(screenOf(event), Math.exp(-amount * 0.0015));
  },
  { passive: false },
);

canvas.addEventListener("auxclick", (event) => event.button === 1 && event.preventDefault());

canvas.addEventListener("contextmenu", (event) => {
  const index = (event.target as Element).getAttribute("data-index");
  if (index === null) return;
  event.preventDefault();
  removePoint(Number(index));
});

canvas.addEventListener("focusin", (event) => {
  const index = (event.target as Element).getAttribute("data-index");
  if (index !== null && selected !== Number(index)) {
    selected = Number(index);
    render();
  }
});

// Clicking away (on the page, not on the drawing or a control such as Delete point) deselects.
document.addEventListener("pointerdown", (event) => {
  const target = event.target as Element;
  if (!stage.contains(target) && !target.closest?.("button, input, select, textarea, label, #point")) deselect();
});

function removePoint(index: number): void {
  const n = live.points.length - 1;
  // The point that takes its place is selected, and keeps the focus for the next key.
  select(n > 0 ? Math.min(index, n - 1) : null, true);
  commit({ ...live, points: live.points.filter((_, i) => i !== index) });
}

/** The point the Add button put in last, while it is still selected and unmoved. */
let lastAdded: { index: number; at: Point; count: number } | null = null;

/** A point from the keyboard or the Add button: after the selected one (halfway along its edge, or a
 * step beyond an open end), else at the middle of the view by the click rule. Pressed again on the
 * point it just added, it splits the longest edge instead, so that repeated presses spread the
 * points along the curve rather than piling them up. */
function addPoint(): void {
  const n = live.points.length;
  let index: number;
  let at: Point;
  const chained =
    lastAdded !== null &&
    selected === lastAdded.index &&
    n === lastAdded.count &&
    live.points[selected][0] === lastAdded.at[0] &&
    live.points[selected][1] === lastAdded.at[1];
  if (chained && n > 1) {
    const edges = live.closed ? n : n - 1;
    let longest = 0;
    for (let i = 1; i < edges; i++) {
      const [p, q, r, t] = [live.points[i], live.points[(i + 1) % n], live.points[longest], live.points[(longest + 1) % n]];
      if (Math.hypot(q[0] - p[0], q[1] - p[1]) > Math.hypot(t[0] - r[0], t[1] - r[1])) longest = i;
    }
    const [p, q] = [live.points[longest], live.points[(longest + 1) % n]];
    at = [(p[0] + q[0]) / 2, (p[1] + q[1]) / 2];
    index = longest + 1;
  } else if (selected !== null && selected < n && n > 1) {
    const p = live.points[selected];
    const last = selected === n - 1 && !live.closed;
    const q = live.points[last ? selected - 1 : (selected + 1) % n];
    at = last ? [2 * p[0] - q[0], 2 * p[1] - q[1]] : [(p[0] + q[0]) / 2, (p[1] + q[1]) / 2];
    index = selected + 1;
  } else {
    at = view.centre;
    index = insertionIndex(live.points, live.closed, at);
  }
  if (snapInput.checked) at = snap(at, gridStep(view.scale));
  select(index, true);
  commit({ ...live, points: [...live.points.slice(0, index), at, ...live.points.slice(index)] });
  lastAdded = { index, at, count: n + 1 };
}

function moveSelected(to: Point): void {
  const index = selected;
  if (index === null) return;
  focusWanted = index;
  commit({ ...live, points: live.points.map((p, i) => (i === index ? to : p)) });
}

function typing(target: EventTarget | null): boolean {
  return target instanceof HTMLInputElement || target instanceof HTMLTextAreaElement || target instanceof HTMLSelectElement;
}

function undoOrRedo(redo: boolean): void {
  live = redo ? history.redo() : history.undo();
  if (selected !== null && selected >= live.points.length) selected = null;
  updateAddress();
  render();
}

document.addEventListener("keydown", (event) => {
  const inField = typing(event.target);
  const mod = event.ctrlKey || event.metaKey;
  if (mod && !inField && event.key.toLowerCase() === "z") {
    event.preventDefault();
    undoOrRedo(event.shiftKey);
    return;
  }
  if (mod && !inField && event.key.toLowerCase() === "y") {
    event.preventDefault();
    undoOrRedo(true);
    return;
  }
  if (inField || mod || event.altKey) return;
  // Space pans while held over the drawing; on a focused button it still presses the button.
  if (event.key === " " && (event.target === document.body || canvas.contains(event.target as Node))) {
    spaceHeld = true;
    canvas.classList.add("can-pan");
    event.preventDefault();
    return;
  }
  if (event.key === "Escape") deselect();
  else if (event.key === "f" || event.key === "F") fitDrawing();
  else if (event.key === "a" || event.key === "A") {
    event.preventDefault();
    addPoint();
  } else if (selected === null || selected >= live.points.length) return;
  else if (event.key === "Delete" || event.key === "Backspace") {
    event.preventDefault();
    removePoint(selected);
  } else if (event.key.startsWith("Arrow")) {
    event.preventDefault();
    const step = snapInput.checked ? gridStep(view.scale) : (event.shiftKey ? 10 : 1) / view.scale;
    const [dx, dy] = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, step], ArrowDown: [0, -step] }[event.key] ?? [0, 0];
    const p = live.points[selected];
    const to: Point = [p[0] + dx, p[1] + dy];
    moveSelected(snapInput.checked ? snap(to, step) : to);
  }
});

document.addEventListener("keyup", (event) => {
  if (event.key === " ") {
    spaceHeld = false;
    canvas.classList.remove("can-pan");
  }
});

for (const [input, axis] of [
  [pointX, 0],
  [pointY, 1],
] as const) {
  input.addEventListener("change", () => {
    const value = input.value.trim() === "" ? Number.NaN : Number(input.value);
    if (selected === null) return;
    if (!Number.isFinite(value)) {
      $("point-note").textContent = `${axis ? "y" : "x"} must be a finite number; the point stays where it is`;
      input.classList.add("invalid");
      return;
    }
    $("point-note").textContent = "";
    input.classList.remove("invalid");
    const p = live.points[selected];
    const index = selected;
    commit({ ...live, points: live.points.map((q, i) => (i === index ? (axis ? [p[0], value] : [value, p[1]]) : q)) });
  });
}

function stopPlaying(): void {
  if (shown === null) return;
  window.clearInterval(player);
  shown = null;
  cache = null;
  render();
}

/** Plays through the levels, 0 to the chosen one, and stops there. */
function play(): void {
  if (shown !== null) {
    stopPlaying();
    return;
  }
  shown = 0;
  probe.played = [0];
  render();
  player = window.setInterval(() => {
    if (shown === null) return;
    if (shown >= live.levels) {
      stopPlaying();
      return;
    }
    shown += 1;
    probe.played.push(shown);
    render();
  }, 600);
}

schemeSelect.addEventListener("change", () => tryCommit({ ...live, scheme: schemeSelect.value, params: kept[schemeSelect.value] ?? {} }));
levelsInput.addEventListener("input", () => {
  stopPlaying();
  tryCommit({ ...live, levels: Number(levelsInput.value) });
});
closedInput.addEventListener("change", () => tryCommit({ ...live, closed: closedInput.checked }));
for (const box of document.querySelectorAll<HTMLInputElement>("#layers input[data-layer]")) {
  box.addEventListener("change", () => {
    layers = { ...layers, [box.dataset.layer!]: box.checked };
    updateAddress();
    render();
  });
}
combInput.addEventListener("input", () => {
  updateAddress(false);
  requestRender();
});
snapInput.addEventListener("change", () => render());
$("undo").addEventListener("click", () => undoOrRedo(false));
$("redo").addEventListener("click", () => undoOrRedo(true));
$("delete").addEventListener("click", () => selected !== null && removePoint(selected));
$("add").addEventListener("click", () => addPoint());
$("fit").addEventListener("click", () => fitDrawing());
$("zoom-in").addEventListener("click", () => zoomAbout([view.width / 2, view.height / 2], ZOOM_STEP));
$("zoom-out").addEventListener("click", () => zoomAbout([view.width / 2, view.height / 2], 1 / ZOOM_STEP));
$("play").addEventListener("click", () => play());
$("clear").addEventListener("click", () => {
  select(null);
  commit({ ...live, points: [] });
});
$<HTMLSelectElement>("preset").addEventListener("change", (event) => {
  const preset = presets.presets.find((p) => p.name === (event.target as HTMLSelectElement).value);
  if (!preset) return;
  select(null);
  view = fitView(preset.points as Point[], view.width, view.height);
  commit({ ...live, points: preset.points as Point[], closed: preset.closed });
  (event.target as HTMLSelectElement).value = "";
});

function download(name: string, type: string, text: string): void {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const link = document.createElement("a");
  link.href = url;
  link.download = name;
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

const finalCurve = () => compute(live, false);
$("export-design").addEventListener("click", () => download("design.json", "application/json", toDesign(live)));
$("export-svg").addEventListener("click", () =>
  download("circlecut.svg", "image/svg+xml", exportSvg(live, finalCurve(), { arcs: layers.arcs, incircle: layers.incircle })),
);
$("export-dxf").addEventListener("click", () => download("circlecut.dxf", "image/vnd.dxf", exportDxf(live, finalCurve())));
$("export-json").addEventListener("click", () => download("circlecut.json", "application/json", exportCurveJson(live, finalCurve())));

function importText(text: string, name: string): void {
  try {
    const next = importDrawing(text, name, live, new DOMParser());
    select(null);
    view = fitView(next.points, view.width, view.height);
    commit(next);
    say(`Opened ${name ? `${name}: ` : ""}${next.points.length} points, ${next.scheme} at level ${next.levels}.`);
    render();
  } catch (error) {
    say(`${name ? `${name}: ` : ""}${(error as Error).message}`, true);
    render();
  }
}

$("import-paste").addEventListener("click", () => importText($<HTMLTextAreaElement>("paste").value, ""));
$<HTMLInputElement>("import-file").addEventListener("change", async (event) => {
  const file = (event.target as HTMLInputElement).files?.[0];
  if (file) importText(await file.text(), file.name);
  (event.target as HTMLInputElement).value = "";
});
stage.addEventListener("dragover", (event) => {
  event.preventDefault();
  stage.classList.add("dropping");
});
stage.addEventListener("dragleave", () => stage.classList.remove("dropping"));
stage.addEventListener("drop", async (event) => {
  event.preventDefault();
  stage.classList.remove("dropping");
  const file = event.dataTransfer?.files[0];
  if (file) importText(await file.text(), file.name);
});

load();
