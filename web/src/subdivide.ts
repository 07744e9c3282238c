/** The level loop: validation once at the boundary, every level in the local frame, the last one
 * mapped back, the kept ends the input's own points. The same contract as the core (docs/schemes.md). */

import { asCount, asLevels, asOptions, asParams, asPoints, show } from "./check.js";
import { fail, InputError } from "./errors.js";
import { type Frame, frameAround, toLocal, toWorld } from "./frame.js";
import type { LinearRule } from "./linear.js";
import type { LocalRule } from "./local.js";
import { levelPairs, stepLen } from "./pairs.js";
import { type Params, Scheme } from "./scheme.js";
import { padded } from "./topology.js";
import type { Point } from "./vec.js";

export interface Options {
  closed?: boolean;
  /** Open curves start and end at their first and last points (default true). */
  keepEnds?: boolean;
  /** Largest output accepted, in points (default 50 million). */
  maxPoints?: number;
}

/** Point counts of levels `0 ..= levels` for an `n`-point polygon; an error over the budget. */
export function levelSizes(scheme: Scheme, n: number, levels: number, options: Options = {}): number[] {
  if (!(scheme instanceof Scheme)) throw new InputError(`scheme must be a Scheme, got ${show(scheme)}`);
  asCount("n", n);
  asLevels(levels);
  const { closed, keepEnds, maxPoints } = asOptions(options);
  const a = scheme.arity;
  const v = scheme.vertexSlots;
  const pairs = scheme.rule.kind === "pairs" ? scheme.rule.rule : null;
  if (pairs && levels > 0 && n < pairs.minPoints(closed, keepEnds)) {
    const needed = pairs.minPoints(closed, keepEnds);
    throw fail("too_few_points", { topology: closed ? "a closed" : "an open", needed, got: n });
  }
  const sizes = [n];
  for (let level = 1; level <= levels; level++) {
    const m = sizes[level - 1];
    const size = pairs
      ? stepLen(pairs.degree, level === 1 ? pairs.initialLen(m, closed, keepEnds) : m, closed, keepEnds)
      : closed
        ? a * m
        : v * m + (a - v) * (m - 1) + (keepEnds && v === 0 ? 2 : 0);
    if (size > maxPoints) {
      throw fail("too_many_points", { size, levels: level, budget: maxPoints });
    }
    sizes.push(size);
  }
  return sizes;
}

/** `levels` levels of `scheme` (a name or a Scheme) over `points`; returns a new array of points. */
export function subdivide(
  points: Point[],
  scheme: string | Scheme = "lian4",
  levels = 1,
  options: Options = {},
  params: Params = {},
): Point[] {
  return run(points, scheme, levels, options, params, false).pop()!;
}

/** Every level `0 ..= levels` at once, each one exactly `subdivide(points, scheme, level)`. */
export function subdivideLevels(
  points: Point[],
  scheme: string | Scheme = "lian4",
  levels = 1,
  options: Options = {},
  params: Params = {},
): Point[][] {
  return run(points, scheme, levels, options, params, true);
}

function run(points: Point[], scheme: string | Scheme, levels: number, options: Options, params: Params, every: boolean): Point[][] {
  const given = asParams(params);
  let chosen: Scheme;
  if (typeof scheme === "string") chosen = Scheme.named(scheme, given as Params);
  else if (scheme instanceof Scheme) chosen = Object.keys(given).length ? scheme.withParams(given as Params) : scheme;
  else throw new InputError(`scheme must be a name or a Scheme, got ${show(scheme)}`);
  const checked = asOptions(options);
  const { closed, keepEnds } = checked;
  const input = asPoints(points, closed ? 3 : 2, closed);
  asLevels(levels);
  levelSizes(chosen, input.length, levels, checked);
  const copy = input.map((p): Point => [p[0], p[1]]);
  if (levels === 0) return [copy];
  const frame = frameAround(input);
  const ends = !closed && keepEnds;
  const cutsEnds = ends && chosen.vertexSlots === 0 && !chosen.linear;
  const results: Point[][] = every ? [copy] : [];
  if (chosen.rule.kind === "pairs") {
    // The state of a level is its points and their normals, carried from level to level.
    const rule = chosen.rule.rule;
    const ext = padded(
      input.map((p) => toLocal(frame, p)),
      closed,
      { before: 1, after: 1 },
      "mirror",
    );
    let state = rule.initial(ext, input.length, closed, keepEnds);
    for (let level = 1; level <= levels; level++) {
      state = levelPairs(state, rule.degree, closed, keepEnds);
      if (every || level === levels)
        results.push(
          finish(
            state.map((q) => q.p),
            input,
            frame,
            ends,
          ),
        );
    }
    return results;
  }
  let current = input.map((p) => toLocal(frame, p));
  let stubs = 0;
  for (let level = 1; level <= levels; level++) {
    const rule = chosen.rule;
    current =
      rule.kind === "linear"
        ? refineLinear(rule.rule, current, closed, keepEnds)
        : refineLocal(rule.rule as LocalRule<unknown>, current, closed, keepEnds, stubs);
    stubs = cutsEnds ? (stubs === 0 ? 2 : stubs * 2) : 0;
    if (every || level === levels) results.push(finish(current, input, frame, ends));
  }
  return results;
}

/** A level mapped out of the frame, with the kept ends the input's own points. */
function finish(local: Point[], input: Point[], frame: Frame, ends: boolean): Point[] {
  const out = local.map((q) => toWorld(frame, q));
  if (ends) {
    out[0] = [input[0][0], input[0][1]];
    out[out.length - 1] = [input[input.length - 1][0], input[input.length - 1][1]];
  }
  const bad = out.findIndex((p) => !Number.isFinite(p[0]) || !Number.isFinite(p[1]));
  if (bad >= 0) throw fail("out_of_range", { index: bad });
  return out;
}

function refineLinear(rule: LinearRule, points: Point[], closed: boolean, keepEnds: boolean): Point[] {
  const n = points.length;
  const pad = rule.padding;
  const ext = padded(points, closed, pad, "straight");
  const a = rule.arity;
  const v = rule.vertexSlots;
  const out: Point[] = [];
  const cutEnds = !closed && keepEnds && v === 0;
  if (cutEnds) out.push(points[0]);
  for (let k = 0; k < (closed ? n : n - 1); k++) rule.apply(ext, k, a, out);
  if (!closed) {
    if (v > 0) rule.apply(ext, n - 1, v, out);
    if (cutEnds) out.push(points[n - 1]);
    if (keepEnds) {
      out[0] = points[0];
      out[out.length - 1] = points[n - 1];
    }
  }
  return out;
}

function refineLocal<V>(rule: LocalRule<V>, points: Point[], closed: boolean, keepEnds: boolean, stubs: number): Point[] {
  const n = points.length;
  const ext = padded(points, closed, { before: 1, after: 1 }, "mirror");
  if (closed) ext.push(points[1 % n]); // P_{n+1}: the far neighbour of the closing edge
  const cutEnds = !closed && keepEnds && rule.vertexSlots === 0;
  const quantity = (i: number): V => {
    if (stubs > 0 && cutEnds && (i < stubs || i + stubs >= n) && rule.flat) return rule.flat(ext[i], ext[i + 1], ext[i + 2]);
    return rule.vertex(ext[i], ext[i + 1], ext[i + 2]);
  };
  const out: Point[] = [];
  if (cutEnds) out.push(points[0]);
  const edges = closed ? n : n - 1;
  let current = quantity(0);
  for (let k = 0; k < edges; k++) {
    const next = quantity(k + 1);
    rule.vertexPoints(ext[k + 1], current, out);
    rule.edgePoints(ext[k + 1], ext[k + 2], current, next, out);
    current = next;
  }
  if (!closed) {
    rule.vertexPoints(ext[n], rule.vertex(ext[n - 1], ext[n], ext[n + 1]), out);
    if (cutEnds) out.push(points[n - 1]);
    if (keepEnds) {
      out[0] = points[0];
      out[out.length - 1] = points[n - 1];
    }
  }
  return out;
}
