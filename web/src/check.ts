/** Validation at the boundary: every argument of a public function passes here once, and a bad one is
 * an `InputError` in the Python package's words (python/circlecut/_checks.py), whatever its type. */

import { fail, InputError } from "./errors.js";
import { DEFAULT_MAX_POINTS, MAX_LEVELS } from "./thresholds.js";
import type { Point } from "./vec.js";

/** A value as a message shows it: never throws (a BigInt, a symbol, a cycle, a huge array). */
export function show(value: unknown): string {
  if (typeof value === "bigint") return `${value}n`;
  if (typeof value === "symbol") return value.toString();
  if (typeof value === "function") return "a function";
  if (value === undefined) return "undefined";
  if (typeof value === "number") return String(value);
  try {
    const text = JSON.stringify(value);
    if (text === undefined) return String(value);
    return text.length > 80 ? `${text.slice(0, 77)}...` : text;
  } catch {
    return Object.prototype.toString.call(value);
  }
}

/** A whole number `>= 0` (a JavaScript number, exact as an integer). */
export function asCount(name: string, value: unknown): number {
  if (typeof value !== "number" || !Number.isSafeInteger(value) || value < 0) {
    throw new InputError(`${name} must be a whole number >= 0, got ${show(value)}`);
  }
  return value;
}

/** A level count the port runs: at most `MAX_LEVELS`. */
export function asLevels(value: unknown): number {
  const levels = asCount("levels", value);
  if (levels > MAX_LEVELS) throw fail("too_many_levels", { levels, max: MAX_LEVELS });
  return levels;
}

/** A finite number `> 0`. */
export function asPositive(name: string, value: unknown): number {
  if (typeof value !== "number" || !Number.isFinite(value) || !(value > 0)) {
    throw new InputError(`${name} must be a finite number > 0, got ${show(value)}`);
  }
  return value;
}

/** `true` or `false`, or the default when left out. */
export function asBool(name: string, value: unknown, otherwise: boolean): boolean {
  if (value === undefined) return otherwise;
  if (typeof value !== "boolean") throw new InputError(`${name} must be true or false, got ${show(value)}`);
  return value;
}

/** The settings of a call, checked: `null` and `undefined` are the defaults. */
export interface Checked {
  closed: boolean;
  keepEnds: boolean;
  maxPoints: number;
}

const OPTION_NAMES = new Set(["closed", "keepEnds", "maxPoints"]);

export function asOptions(options: unknown): Checked {
  if (options === undefined || options === null) return { closed: true, keepEnds: true, maxPoints: DEFAULT_MAX_POINTS };
  if (typeof options !== "object" || Array.isArray(options)) {
    throw new InputError(`options must be an object ({ closed, keepEnds, maxPoints }), got ${show(options)}`);
  }
  const given = options as Record<string, unknown>;
  for (const key of Object.keys(given)) {
    if (!OPTION_NAMES.has(key)) {
      throw new InputError(`options has no setting "${key}" (it takes: ${[...OPTION_NAMES].join(", ")})`);
    }
  }
  return {
    closed: asBool("closed", given.closed, true),
    keepEnds: asBool("keepEnds", given.keepEnds, true),
    maxPoints: given.maxPoints === undefined ? DEFAULT_MAX_POINTS : asCount("maxPoints", given.maxPoints),
  };
}

/** An array of `[x, y]` pairs of finite numbers (a copy is not made); `needed` points at least. */
export function asPoints(points: unknown, needed: number, closed: boolean): Point[] {
  if (!Array.isArray(points)) throw new InputError(`points must be an array of [x, y], got ${show(points)}`);
  for (let i = 0; i < points.length; i++) {
    if (!(i in points)) throw new InputError(`point ${i} is missing (a sparse array)`);
    const p: unknown = points[i];
    if (!Array.isArray(p) || p.length !== 2 || typeof p[0] !== "number" || typeof p[1] !== "number") {
      throw new InputError(`point ${i} must be [x, y] with two numbers, got ${show(p)}`);
    }
    if (!Number.isFinite(p[0]) || !Number.isFinite(p[1])) throw fail("non_finite", { index: i, x: p[0], y: p[1] });
  }
  if (points.length < needed) {
    throw fail("too_few_points", { topology: closed ? "a closed" : "an open", needed, got: points.length });
  }
  return points as Point[];
}

/** Scheme parameters: an object of values by name (`null`, `undefined`: none); the scheme checks
 * each value against its range. */
export function asParams(params: unknown): Record<string, unknown> {
  if (params === undefined || params === null) return {};
  if (typeof params !== "object" || Array.isArray(params)) {
    throw new InputError(`params must be an object of numbers by name, got ${show(params)}`);
  }
  return params as Record<string, unknown>;
}
