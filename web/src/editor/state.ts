/** The editor's document (what undo, the address and the files carry) and its history. Pure: no DOM. */
import { InputError, levelSizes, type Point, Scheme } from "../index.js";

export interface Drawing {
  points: Point[];
  closed: boolean;
  scheme: string;
  params: Record<string, number>;
  levels: number;
}

export const MAX_LEVELS = 10;

/** The most points the editor draws: past it a redraw takes seconds (lian3 at level 10 is 472k points). */
export const MAX_OUTPUT_POINTS = 250_000;
const THOUSANDS = new Intl.NumberFormat("en");

export const DEFAULT_DRAWING: Drawing = {
  points: [
    [0, 0],
    [4, 0],
    [1, 3],
  ],
  closed: true,
  scheme: "lian4",
  params: {},
  levels: 6,
};

/** The drawing checked as a whole: known scheme, parameters in range, levels 0–10, finite points. */
export function checked(drawing: Drawing): Drawing {
  const scheme = Scheme.named(drawing.scheme, drawing.params); // throws InputError naming the problem
  if (!Number.isInteger(drawing.levels) || drawing.levels < 0 || drawing.levels > MAX_LEVELS) {
    throw new InputError(`levels must be a whole number from 0 to ${MAX_LEVELS}, got ${drawing.levels}`);
  }
  drawing.points.forEach((p, i) => {
    if (!Array.isArray(p) || p.length !== 2 || !p.every((c) => typeof c === "number" && Number.isFinite(c))) {
      throw new InputError(`point ${i} must be [x, y] with two finite numbers, got ${JSON.stringify(p)}`);
    }
  });
  if (typeof drawing.closed !== "boolean") throw new InputError(`closed must be true or false, got ${drawing.closed}`);
  let count = 0;
  try {
    count = levelSizes(scheme, drawing.points.length, drawing.levels, { closed: drawing.closed })[drawing.levels];
  } catch {
    count = 0; // too few points to subdivide yet: the drawing says so, not this check
  }
  if (count > MAX_OUTPUT_POINTS) {
    throw new InputError(
      `level ${drawing.levels} would draw ${THOUSANDS.format(count)} points, over the editor's limit of ` +
        `${THOUSANDS.format(MAX_OUTPUT_POINTS)}: choose fewer levels (circlecut smooth has no such limit)`,
    );
  }
  return { ...drawing, params: { ...scheme.params }, points: drawing.points.map((p) => [p[0], p[1]]) };
}

/** What the address keeps beside the drawing: the view (its centre and the span of drawing units
 * across the canvas's shorter side, so that it fits any window), the layers shown, the comb's scale. */
export interface Extras {
  view?: { centre: Point; span: number };
  layers?: string[];
  comb?: number;
}

/** The drawing (and the view and layers) as the address's fragment, and back. */
export function toHash(d: Drawing, extras: Extras = {}): string {
  const data: Record<string, unknown> = { p: d.points, c: d.closed, s: d.scheme, k: d.params, l: d.levels };
  if (extras.view) data.v = [extras.view.centre[0], extras.view.centre[1], extras.view.span];
  if (extras.layers) data.y = extras.layers;
  if (extras.comb !== undefined) data.q = extras.comb;
  return `#${encodeURIComponent(JSON.stringify(data))}`;
}

export function fromHash(hash: string): Drawing | null {
  return readHash(hash)?.drawing ?? null;
}

/** The drawing and what else the address holds; a view or layers that make no sense are left out. */
export function readHash(hash: string): { drawing: Drawing; extras: Extras } | null {
  if (!hash || hash === "#") return null;
  const data = JSON.parse(decodeURIComponent(hash.replace(/^#/, "")));
  const drawing = checked({ points: data.p, closed: data.c, scheme: data.s, params: data.k ?? {}, levels: data.l });
  const extras: Extras = {};
  const v = data.v;
  if (Array.isArray(v) && v.length === 3 && v.every((c) => typeof c === "number" && Number.isFinite(c)) && v[2] > 0) {
    extras.view = { centre: [v[0], v[1]], span: v[2] };
  }
  if (Array.isArray(data.y) && data.y.every((name: unknown) => typeof name === "string")) extras.layers = data.y;
  if (typeof data.q === "number" && Number.isFinite(data.q) && data.q > 0) extras.comb = data.q;
  return { drawing, extras };
}

/** The design file: the control polygon as a curve object of the CLI's JSON, with the settings that
 * make the curve; `circlecut smooth design.json` smooths it with them (its options override them). */
export function toDesign(d: Drawing): string {
  const design = { scheme: d.scheme, params: d.params, levels: d.levels };
  return `${JSON.stringify({ points: d.points, closed: d.closed, design })}\n`;
}

/** The scheme and parameters a file names, else the current scheme with its defaults. */
function schemeOf(source: Record<string, unknown>, current: Drawing): { scheme: string; params: Record<string, number> } {
  return {
    scheme: typeof source.scheme === "string" ? source.scheme : current.scheme,
    params: (source.params as Record<string, number>) ?? {},
  };
}

/** Reads the CLI's JSON: a list of [x, y], a curve object, or a list of curve objects (the first one),
 * its points the new control polygon. A design file (`toDesign`) brings its settings back too. */
export function fromJson(text: string, current: Drawing): Drawing {
  let data: unknown;
  try {
    data = JSON.parse(text);
  } catch (error) {
    throw new InputError(`JSON: ${(error as Error).message}`);
  }
  if (Array.isArray(data) && data.length > 0 && data.every((c) => c !== null && typeof c === "object" && !Array.isArray(c))) {
    data = data[0];
  }
  if (Array.isArray(data)) return checked({ ...current, points: data as Point[] });
  if (data === null || typeof data !== "object" || !("points" in data)) {
    throw new InputError('JSON: expected a list of [x, y], a curve object with "points", or a list of them');
  }
  const curve = data as Record<string, unknown>;
  const closed = typeof curve.closed === "boolean" ? curve.closed : current.closed;
  const design = curve.design;
  if (design !== undefined) {
    if (design === null || typeof design !== "object" || Array.isArray(design)) {
      throw new InputError('JSON: "design" must be an object with "scheme", "params" and "levels"');
    }
    const settings = design as Record<string, unknown>;
    const levels = settings.levels === undefined ? current.levels : (settings.levels as number);
    return checked({ points: curve.points as Point[], closed, ...schemeOf(settings, current), levels });
  }
  if (Array.isArray(curve.control)) {
    // The editor's JSON before design files: the curve, with its control polygon and settings beside it.
    const levels = typeof curve.levels === "number" ? curve.levels : current.levels;
    return checked({ points: curve.control as Point[], closed, ...schemeOf(curve, current), levels });
  }
  return checked({ ...current, points: curve.points as Point[], closed });
}

/** Undo and redo over snapshots of the drawing. */
export class History {
  private past: Drawing[] = [];
  private future: Drawing[] = [];

  constructor(private current: Drawing) {}

  get now(): Drawing {
    return this.current;
  }

  get canUndo(): boolean {
    return this.past.length > 0;
  }

  get canRedo(): boolean {
    return this.future.length > 0;
  }

  /** A new state; a change that alters nothing is not recorded. */
  commit(next: Drawing): void {
    if (JSON.stringify(next) === JSON.stringify(this.current)) return;
    this.past.push(this.current);
    if (this.past.length > 500) this.past.shift();
    this.future = [];
    this.current = next;
  }

  undo(): Drawing {
    const previous = this.past.pop();
    if (previous) {
      this.future.push(this.current);
      this.current = previous;
    }
    return this.current;
  }

  redo(): Drawing {
    const next = this.future.pop();
    if (next) {
      this.past.push(this.current);
      this.current = next;
    }
    return this.current;
  }
}
