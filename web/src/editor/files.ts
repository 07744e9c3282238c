/** The editor's files: what it writes (SVG and DXF in drawing units, the curve as the CLI's JSON, the
 * design file) and what it reads (design files, the CLI's JSON, GeoJSON, SVG paths). Pure: no DOM but
 * a `DOMParser` passed in for SVG. */
import { pathData as arcPath } from "../arcs.js";
import { InputError, incircle, type Point } from "../index.js";
import { curveArcs, type Result } from "./draw.js";
import { checked, type Drawing, fromJson, toDesign } from "./state.js";

/** Coordinates as JavaScript prints them: the shortest text that reads back to the same float64. */
const num = (v: number) => String(v);

function polylineData(points: Point[], closed: boolean): string {
  if (points.length === 0) return "";
  return `M${points.map((p) => `${num(p[0])},${num(p[1])}`).join(" L")}${closed && points.length > 2 ? " Z" : ""}`;
}

/** A standalone SVG in drawing units: paths hold the core's coordinates exactly (y up, inside one
 * `scale(1 -1)` group), the viewBox frames them, strokes keep their width in pixels. The design rides
 * along in `<metadata>`, so that the editor reads the file back as it was. */
export function exportSvg(d: Drawing, result: Result, options: { arcs: boolean; incircle: boolean }): string {
  const every = [...d.points, ...result.final];
  let [x0, y0, x1, y1] = [0, 0, 1, 1];
  if (every.length) {
    [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
    for (const [x, y] of every) [x0, y0, x1, y1] = [Math.min(x0, x), Math.min(y0, y), Math.max(x1, x), Math.max(y1, y)];
  }
  const span = Math.max(x1 - x0, y1 - y0, 1e-9);
  const m = 0.05 * span;
  const [w, h] = [x1 - x0 + 2 * m, y1 - y0 + 2 * m];
  const pixels = (v: number) => Math.max(1, Math.round((800 * v) / Math.max(w, h)));
  const parts: string[] = [];
  const circle = options.incircle && d.closed ? incircle(d.points) : null;
  if (circle)
    parts.push(`<circle class="incircle" cx="${num(circle.centre[0])}" cy="${num(circle.centre[1])}" r="${num(circle.radius)}"/>`);
  parts.push(`<path class="control" d="${polylineData(d.points, d.closed)}"/>`);
  if (result.final.length) parts.push(`<path class="curve" d="${polylineData(result.final, d.closed)}"/>`);
  if (options.arcs && result.final.length) {
    const pieces = curveArcs(d, result.final);
    parts.push(`<path class="arcs" d="${arcPath(pieces, d.closed)}"/>`);
  }
  const style =
    ".control{fill:none;stroke:#8a93a3;stroke-width:1.2px;stroke-dasharray:5 4}.curve{fill:none;stroke:#1f5fbf;stroke-width:2.2px;stroke-linejoin:round}.incircle{fill:none;stroke:#c2185b;stroke-width:1.2px;stroke-dasharray:3 3}.arcs{fill:none;stroke:#2e8b57;stroke-width:1.6px}path,circle{vector-effect:non-scaling-stroke}";
  const design = toDesign(d).trim().replace(/&/g, "&amp;").replace(/</g, "&lt;");
  return (
    `<svg xmlns="http://www.w3.org/2000/svg" viewBox="${num(x0 - m)} ${num(-y1 - m)} ${num(w)} ${num(h)}" width="${pixels(w)}" height="${pixels(h)}">` +
    `<title>circlecut ${d.scheme}, ${d.levels} levels</title><metadata id="circlecut-design">${design}</metadata><style>${style}</style>` +
    `<g transform="scale(1 -1)">${parts.join("")}</g></svg>\n`
  );
}

/** The curve as a DXF drawing (R12, read by every CAD program): one POLYLINE on layer CURVE, closed
 * when the curve is, its vertices the core's coordinates exactly. */
export function exportDxf(d: Drawing, result: Result): string {
  const points = result.error === null ? result.final : d.points;
  const lines = ["0", "SECTION", "2", "ENTITIES", "0", "POLYLINE", "8", "CURVE", "66", "1", "70", d.closed ? "1" : "0"];
  lines.push("10", "0.0", "20", "0.0", "30", "0.0");
  for (const [x, y] of points) lines.push("0", "VERTEX", "8", "CURVE", "10", num(x), "20", num(y), "30", "0.0");
  lines.push("0", "SEQEND", "8", "CURVE", "0", "ENDSEC", "0", "EOF");
  return `${lines.join("\n")}\n`;
}

/** The curve as the CLI's JSON curve object: its points and whether it is closed. */
export function exportCurveJson(d: Drawing, result: Result): string {
  const points = result.error === null ? result.final : d.points;
  return `${JSON.stringify({ points, closed: d.closed })}\n`;
}

/** A closed ring without the repeat of its first point at its end (GeoJSON's rings and many SVG paths have one). */
function withoutClosingPoint(points: Point[]): Point[] {
  if (points.length < 2) return points;
  const [first, last] = [points[0], points[points.length - 1]];
  return first[0] === last[0] && first[1] === last[1] ? points.slice(0, -1) : points;
}

/** The first ring or line of GeoJSON (a FeatureCollection, a Feature or a geometry). */
function fromGeoJson(data: Record<string, unknown>, current: Drawing): Drawing {
  let geometry: unknown = data;
  if (data.type === "FeatureCollection") {
    const features = Array.isArray(data.features) ? data.features : [];
    geometry = features.map((f: { geometry?: unknown }) => f?.geometry).find((g: unknown) => g);
  } else if (data.type === "Feature") geometry = data.geometry;
  const g = geometry as { type?: string; coordinates?: unknown } | undefined;
  const c = g?.coordinates as unknown[] | undefined;
  let ring: unknown;
  let closed = false;
  if (g?.type === "Polygon") [ring, closed] = [c?.[0], true];
  else if (g?.type === "MultiPolygon") [ring, closed] = [(c?.[0] as unknown[] | undefined)?.[0], true];
  else if (g?.type === "LineString") ring = c;
  else if (g?.type === "MultiLineString") ring = c?.[0];
  if (!Array.isArray(ring)) throw new InputError("GeoJSON: no Polygon or LineString with coordinates found");
  const points = ring.map((p: unknown) => (Array.isArray(p) ? [p[0], p[1]] : p)) as Point[];
  return checked({ ...current, points: closed ? withoutClosingPoint(points) : points, closed });
}

const NUMBER = /[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?/g;

/** The first subpath of SVG path data, curved segments by their end points (as `--svg-endpoints`). */
export function pathPoints(d: string): { points: Point[]; closed: boolean } {
  const tokens = d.match(/[a-zA-Z]|[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?/g) ?? [];
  const arity: Record<string, number> = { m: 2, l: 2, h: 1, v: 1, c: 6, s: 4, q: 4, t: 2, a: 7, z: 0 };
  const points: Point[] = [];
  let [x, y] = [0, 0];
  let command = "";
  let i = 0;
  while (i < tokens.length) {
    if (/[a-zA-Z]/.test(tokens[i])) {
      command = tokens[i++];
      const lower = command.toLowerCase();
      if (!(lower in arity)) throw new InputError(`SVG: unknown path command "${command}"`);
      if (lower === "z") return { points, closed: true };
      if (lower === "m" && points.length) return { points, closed: false }; // a second subpath
      continue;
    }
    if (!command) throw new InputError("SVG: path data must start with M");
    const lower = command.toLowerCase();
    const args = tokens.slice(i, i + arity[lower]).map(Number);
    if (args.length < arity[lower] || args.some((v) => !Number.isFinite(v)))
      throw new InputError(`SVG: "${command}" needs ${arity[lower]} numbers`);
    i += arity[lower];
    const relative = command === lower;
    if (lower === "h") x = relative ? x + args[0] : args[0];
    else if (lower === "v") y = relative ? y + args[0] : args[0];
    else {
      const [ex, ey] = args.slice(-2);
      [x, y] = relative ? [x + ex, y + ey] : [ex, ey];
    }
    points.push([x, y]);
    if (lower === "m") command = relative ? "l" : "L"; // numbers after M are line-tos
  }
  return { points, closed: false };
}

/** The SVG file's curve: the design this editor wrote into it, or else the first path, polygon or
 * polyline, y turned up (SVG's y runs down) unless it sits in a `scale(1 -1)` group as exported. */
function fromSvg(text: string, current: Drawing, parser: DOMParser): Drawing {
  const doc = parser.parseFromString(text, "image/svg+xml");
  if (doc.querySelector("parsererror")) throw new InputError("SVG: the file is not well-formed XML");
  const design = doc.getElementById("circlecut-design")?.textContent;
  if (design) return fromJson(design, current);
  const element = doc.querySelector("path, polygon, polyline");
  if (!element) throw new InputError("SVG: no path, polygon or polyline found");
  let shape: { points: Point[]; closed: boolean };
  if (element.tagName === "path") shape = pathPoints(element.getAttribute("d") ?? "");
  else {
    const values = (element.getAttribute("points") ?? "").match(NUMBER)?.map(Number) ?? [];
    const points: Point[] = [];
    for (let k = 0; k + 1 < values.length; k += 2) points.push([values[k], values[k + 1]]);
    shape = { points, closed: element.tagName === "polygon" };
  }
  let flipped = false;
  for (let e: Element | null = element; e; e = e.parentElement) {
    const transform = e.getAttribute("transform");
    if (!transform) continue;
    if (/^\s*scale\(\s*1[\s,]+-1\s*\)\s*$/.test(transform)) flipped = !flipped;
    else throw new InputError(`SVG: the transform "${transform}" is not read: flatten transforms before importing`);
  }
  const points = shape.points.map(([x, y]) => [x, flipped ? y : y === 0 ? 0 : -y] as Point);
  return checked({ ...current, points: shape.closed ? withoutClosingPoint(points) : points, closed: shape.closed });
}

/** Any file the editor reads, told apart by its name or, failing that, its first character. */
export function importDrawing(text: string, name: string, current: Drawing, parser?: DOMParser): Drawing {
  const lower = name.toLowerCase();
  const trimmed = text.trimStart();
  if (lower.endsWith(".svg") || trimmed.startsWith("<")) {
    if (!parser) throw new InputError("SVG: no XML parser here");
    return fromSvg(text, current, parser);
  }
  let data: unknown;
  try {
    data = JSON.parse(text);
  } catch (error) {
    throw new InputError(`${name ? `${name}: ` : ""}not JSON, GeoJSON or SVG (${(error as Error).message})`);
  }
  const type = (data as { type?: unknown } | null)?.type;
  if (typeof type === "string" && /^(FeatureCollection|Feature|Polygon|MultiPolygon|LineString|MultiLineString)$/.test(type)) {
    return fromGeoJson(data as Record<string, unknown>, current);
  }
  return fromJson(text, current);
}
