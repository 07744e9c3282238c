/** The editor page: control polygon editing, scheme controls, layers, presets, files, the address. */
import { type Point, schemes } from "../index.js";
import presets from "../presets.json" with { type: "json" };
import {
  compute,
  DEFAULT_LAYERS,
  drawingMarkup,
  exportJson,
  exportSvg,
  fitView,
  type Layers,
  toScreen,
  toWorld,
  type View,
} from "./draw.js";
import { checked, DEFAULT_DRAWING, type Drawing, fromHash, fromJson, History, MAX_LEVELS, toHash } from "./state.js";

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const canvas = $("canvas") as unknown as SVGSVGElement;
const status = $("status");
const schemeSelect = $<HTMLSelectElement>("scheme");
const paramsBox = $("params");
const levelsInput = $<HTMLInputElement>("levels");
const closedInput = $<HTMLInputElement>("closed");
const countOutput = $("count");
/** One formatter for every redraw: `toLocaleString` builds a new one each call. */
const THOUSANDS = new Intl.NumberFormat("en");

let history: History;
let layers: Layers = { ...DEFAULT_LAYERS };
let view: View = fitView([], 800, 600);
let selected: number | null = null;
let drag: { index: number; moved: boolean; before: Drawing } | null = null;
/** While dragging, the drawing shown differs from the committed one. */
let live: Drawing;
let message: { text: string; error: boolean } | null = null;

/** For the browser tests and the curious: the last redraw's duration and the current state. */
const probe = {
  redrawMs: 0,
  redraws: 0,
  phases: { compute: 0, markup: 0, dom: 0, controls: 0 },
  drawing: () => live,
  view: () => view,
  toScreen: (p: Point) => toScreen(view, p),
};
(window as unknown as { circlecut: typeof probe }).circlecut = probe;

function say(text: string, error = false): void {
  message = { text, error };
}

function load(): void {
  let initial = checked(DEFAULT_DRAWING);
  try {
    initial = fromHash(location.hash) ?? initial;
  } catch (error) {
    say(`The address holds no valid drawing (${(error as Error).message}); starting afresh.`, true);
  }
  history = new History(initial);
  live = initial;
  for (const info of schemes()) schemeSelect.add(new Option(`${info.name} — ${info.summary}`, info.name));
  for (const preset of presets.presets) $<HTMLSelectElement>("preset").add(new Option(preset.label, preset.name));
  levelsInput.max = String(MAX_LEVELS);
  resize(true);
  new ResizeObserver(() => resize(false)).observe(canvas);
}

function resize(fit: boolean): void {
  const { width, height } = canvas.getBoundingClientRect();
  if (width === 0 || height === 0) return;
  view = fit ? fitView(live.points, width, height) : { ...view, width, height };
  canvas.setAttribute("viewBox", `0 0 ${width} ${height}`);
  render();
}

/** Commits a new drawing: history, address, controls, picture. */
function commit(next: Drawing): void {
  history.commit(checked(next));
  live = history.now;
  window.history.replaceState(null, "", toHash(live));
  render();
}

function syncControls(): void {
  schemeSelect.value = live.scheme;
  levelsInput.value = String(live.levels);
  $("levels-value").textContent = String(live.levels);
  closedInput.checked = live.closed;
  for (const box of document.querySelectorAll<HTMLInputElement>("#layers input")) box.checked = layers[box.dataset.layer as keyof Layers];
  const info = schemes().find((s) => s.name === live.scheme)!;
  const wanted = info.params.map((p) => p.name).join(",");
  if (paramsBox.dataset.for !== `${info.name}:${wanted}`) {
    paramsBox.dataset.for = `${info.name}:${wanted}`;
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
        input.type = "number";
        input.id = `param-${p.name}`;
        input.step = p.range.integer ? "1" : p.name === "eps" ? "any" : "0.01";
        if (p.range.integer) {
          input.min = String(p.range.low);
          input.max = String(p.range.high);
        }
        input.dataset.param = p.name;
        input.addEventListener("change", () => {
          const value = Number(input.value);
          tryCommit({ ...live, params: { ...live.params, [p.name]: value } });
        });
        label.append(`${p.name === "kappa" ? "κ (kappa)" : p.name === "eps" ? "ε (eps)" : p.name} — ${p.range.text}`, input);
        return label;
      }),
    );
  }
  for (const input of paramsBox.querySelectorAll<HTMLInputElement>("input")) {
    if (document.activeElement !== input) input.value = String(live.params[input.dataset.param!]);
  }
  $<HTMLButtonElement>("undo").disabled = !history.canUndo;
  $<HTMLButtonElement>("redo").disabled = !history.canRedo;
  $<HTMLButtonElement>("delete").disabled = selected === null;
  $<HTMLButtonElement>("insert").disabled = selected === null;
}

const SVG = "http://www.w3.org/2000/svg";
const picture = document.createElementNS(SVG, "g");
const edgeLayer = document.createElementNS(SVG, "g");
const handleLayer = document.createElementNS(SVG, "g");
canvas.append(picture, edgeLayer, handleLayer);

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

function render(): void {
  const start = performance.now();
  const result = compute(live, layers.levels);
  const computed = performance.now();
  const markup = drawingMarkup(live, result, layers, view);
  const built = performance.now();
  picture.innerHTML = markup;
  const n = live.points.length;
  const screen = live.points.map((p) => toScreen(view, p));
  const edgeCount = n < 2 ? 0 : live.closed ? n : n - 1;
  pool(edgeLayer, edgeCount, "line", (e, i) => {
    e.setAttribute("class", "edge-hit");
    e.setAttribute("data-edge", String(i));
  }).forEach((e, i) => {
    const [a, b] = [screen[i], screen[(i + 1) % n]];
    e.setAttribute("x1", String(a[0]));
    e.setAttribute("y1", String(a[1]));
    e.setAttribute("x2", String(b[0]));
    e.setAttribute("y2", String(b[1]));
  });
  pool(handleLayer, n, "circle", (e, i) => {
    e.setAttribute("data-index", String(i));
    e.setAttribute("r", "6");
    e.setAttribute("tabindex", "0");
    e.setAttribute("role", "button");
  }).forEach((e, i) => {
    const p = live.points[i];
    e.setAttribute("class", i === selected ? "handle selected" : "handle");
    e.setAttribute("cx", String(screen[i][0]));
    e.setAttribute("cy", String(screen[i][1]));
    e.setAttribute("aria-label", `point ${i} at (${p[0].toPrecision(4)}, ${p[1].toPrecision(4)})`);
  });
  const drawn = performance.now();
  syncControls();
  const count = result.count === null ? "" : `${THOUSANDS.format(result.count)} points at level ${live.levels}`;
  if (countOutput.textContent !== count) countOutput.textContent = count;
  const end = performance.now();
  probe.phases = { compute: computed - start, markup: built - computed, dom: drawn - built, controls: end - drawn };
  probe.redrawMs = end - start;
  probe.redraws += 1;
  if (message) {
    status.textContent = message.text;
    status.classList.toggle("error", message.error);
    message = null;
  } else if (result.error) {
    status.textContent = result.error;
    status.classList.add("error");
  } else {
    status.textContent = `${live.points.length} control points · redraw ${probe.redrawMs.toFixed(1)} ms`;
    status.classList.remove("error");
  }
}

function tryCommit(next: Drawing): void {
  try {
    commit(checked(next));
  } catch (error) {
    say((error as Error).message, true);
    render();
  }
}

function pointer(event: PointerEvent): Point {
  const box = canvas.getBoundingClientRect();
  return toWorld(view, [event.clientX - box.left, event.clientY - box.top]);
}

canvas.addEventListener("pointerdown", (event) => {
  if (event.button !== 0) return;
  const target = event.target as Element;
  const at = pointer(event);
  const index = target.getAttribute("data-index");
  const edge = target.getAttribute("data-edge");
  const before = live;
  if (index !== null) {
    selected = Number(index);
  } else if (edge !== null) {
    selected = Number(edge) + 1;
    live = { ...live, points: [...live.points.slice(0, selected), at, ...live.points.slice(selected)] };
  } else {
    selected = live.points.length;
    live = { ...live, points: [...live.points, at] };
  }
  drag = { index: selected, moved: index === null, before };
  canvas.setPointerCapture(event.pointerId);
  render();
  event.preventDefault();
});

canvas.addEventListener("pointermove", (event) => {
  if (!drag) return;
  const at = pointer(event);
  live = { ...live, points: live.points.map((p, i) => (i === drag!.index ? at : p)) };
  drag.moved = true;
  render();
});

canvas.addEventListener("pointerup", () => {
  if (!drag) return;
  const moved = drag.moved;
  drag = null;
  if (moved) commit(live);
  else render();
});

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

function removePoint(index: number): void {
  selected = null;
  commit({ ...live, points: live.points.filter((_, i) => i !== index) });
}

function insertAfter(index: number): void {
  const n = live.points.length;
  const p = live.points[index];
  const q = live.points[(index + 1) % n];
  const at: Point = index === n - 1 && !live.closed ? [p[0] + 20 / view.scale, p[1]] : [(p[0] + q[0]) / 2, (p[1] + q[1]) / 2];
  selected = index + 1;
  commit({ ...live, points: [...live.points.slice(0, index + 1), at, ...live.points.slice(index + 1)] });
}

document.addEventListener("keydown", (event) => {
  const typing =
    event.target instanceof HTMLInputElement || event.target instanceof HTMLTextAreaElement || event.target instanceof HTMLSelectElement;
  const mod = event.ctrlKey || event.metaKey;
  if (mod && event.key.toLowerCase() === "z" && !typing) {
    event.preventDefault();
    live = event.shiftKey ? history.redo() : history.undo();
    window.history.replaceState(null, "", toHash(live));
    render();
    return;
  }
  if (mod && event.key.toLowerCase() === "y" && !typing) {
    event.preventDefault();
    live = history.redo();
    window.history.replaceState(null, "", toHash(live));
    render();
    return;
  }
  if (typing || selected === null || selected >= live.points.length) return;
  if (event.key === "Delete" || event.key === "Backspace") {
    event.preventDefault();
    removePoint(selected);
  } else if (event.key === "i" || event.key === "I") {
    event.preventDefault();
    insertAfter(selected);
  } else if (event.key.startsWith("Arrow")) {
    event.preventDefault();
    const step = (event.shiftKey ? 10 : 1) / view.scale;
    const [dx, dy] = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, step], ArrowDown: [0, -step] }[event.key] ?? [0, 0];
    const index = selected;
    commit({ ...live, points: live.points.map((p, i) => (i === index ? [p[0] + dx, p[1] + dy] : p)) });
  }
});

schemeSelect.addEventListener("change", () => tryCommit({ ...live, scheme: schemeSelect.value, params: {} }));
levelsInput.addEventListener("input", () => tryCommit({ ...live, levels: Number(levelsInput.value) }));
closedInput.addEventListener("change", () => tryCommit({ ...live, closed: closedInput.checked }));
for (const box of document.querySelectorAll<HTMLInputElement>("#layers input")) {
  box.addEventListener("change", () => {
    layers = { ...layers, [box.dataset.layer!]: box.checked };
    render();
  });
}
$("undo").addEventListener("click", () => {
  live = history.undo();
  window.history.replaceState(null, "", toHash(live));
  render();
});
$("redo").addEventListener("click", () => {
  live = history.redo();
  window.history.replaceState(null, "", toHash(live));
  render();
});
$("delete").addEventListener("click", () => selected !== null && removePoint(selected));
$("insert").addEventListener("click", () => selected !== null && insertAfter(selected));
$("clear").addEventListener("click", () => {
  selected = null;
  commit({ ...live, points: [] });
});
$<HTMLSelectElement>("preset").addEventListener("change", (event) => {
  const preset = presets.presets.find((p) => p.name === (event.target as HTMLSelectElement).value);
  if (!preset) return;
  selected = null;
  live = { ...live, points: preset.points as Point[], closed: preset.closed };
  view = fitView(live.points, view.width, view.height);
  commit(live);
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

$("export-svg").addEventListener("click", () => download("circlecut.svg", "image/svg+xml", exportSvg(live, compute(live, false), layers)));
$("export-json").addEventListener("click", () => download("circlecut.json", "application/json", exportJson(live, compute(live, false))));

function importText(text: string): void {
  try {
    const next = fromJson(text, live);
    selected = null;
    view = fitView(next.points, view.width, view.height);
    commit(next);
    say(`Imported ${next.points.length} points.`);
    render();
  } catch (error) {
    say((error as Error).message, true);
    render();
  }
}

$("import-paste").addEventListener("click", () => importText($<HTMLTextAreaElement>("paste").value));
$<HTMLInputElement>("import-file").addEventListener("change", async (event) => {
  const file = (event.target as HTMLInputElement).files?.[0];
  if (file) importText(await file.text());
  (event.target as HTMLInputElement).value = "";
});

load();
