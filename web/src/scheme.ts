/** Scheme objects: a registry name with immutable parameter values; `withParams` returns a new one.
 * The names, arities, masks, parameters, defaults and ranges come from the core's registry
 * (registry.ts, generated), and each nonlinear scheme's rule from rules/. */

import { asParams, show } from "./check.js";
import { fail, InputError } from "./errors.js";
import { LinearRule, type Mask } from "./linear.js";
import type { LocalRule } from "./local.js";
import type { PairRule } from "./pairs.js";
import { type ParamRange, SCHEMES, type SchemeInfo } from "./registry.js";
import { type Params, RULES } from "./rules/index.js";

export type { Params, SchemeInfo };
export type Rule = { kind: "linear"; rule: LinearRule } | { kind: "local"; rule: LocalRule<unknown> } | { kind: "pairs"; rule: PairRule };

/** The registry of built-in schemes, as the core and the CLI list it. */
export const schemes = (): readonly SchemeInfo[] => SCHEMES;

/** Whether `x` lies in `range`. */
export function inRange(range: ParamRange, x: number): boolean {
  const above = range.lowOpen ? x > range.low : x >= range.low;
  const below = range.highOpen ? x < range.high : x <= range.high;
  return above && below && Number.isFinite(x) && (!range.integer || Number.isInteger(x));
}

function build(info: SchemeInfo, params: Params): Rule {
  if (info.masks) {
    const w = info.params.length ? params[info.params[0].name] : 0;
    const masks: Mask[] = info.masks.map((mask) => mask.map(([offset, weight, slope]) => [offset, weight + slope * w]));
    return { kind: "linear", rule: new LinearRule(masks, info.vertexSlots) };
  }
  const made = RULES[info.name](params);
  return "kind" in made && made.kind === "pairs" ? { kind: "pairs", rule: made } : { kind: "local", rule: made as LocalRule<unknown> };
}

export class Scheme {
  readonly info: SchemeInfo;
  readonly params: Readonly<Params>;
  readonly rule: Rule;

  private constructor(info: SchemeInfo, params: Params) {
    this.info = info;
    this.params = Object.freeze({ ...params });
    this.rule = build(info, params);
    Object.freeze(this);
  }

  static named(name: string, params: Params = {}): Scheme {
    if (typeof name !== "string") throw new InputError(`scheme must be a name, got ${show(name)}`);
    const info = SCHEMES.find((s) => s.name === name);
    if (!info) throw fail("unknown_scheme", { name, known: SCHEMES.map((s) => s.name).join(", ") });
    const defaults = Object.fromEntries(info.params.map((q) => [q.name, q.default]));
    return new Scheme(info, defaults).withParams(params);
  }

  /** A copy with these parameters changed, each checked against its range. */
  withParams(params: Params): Scheme {
    const next: Record<string, number> = { ...this.params };
    for (const [key, value] of Object.entries(asParams(params))) {
      const spec = this.info.params.find((q) => q.name === key);
      if (!spec) {
        const known = this.info.params.map((q) => q.name);
        throw fail("unknown_parameter", {
          scheme: this.name,
          name: key,
          known: known.length ? `it takes: ${known.join(", ")}` : "it takes no parameters",
        });
      }
      if (typeof value !== "number") {
        throw new InputError(`${this.name}: parameter ${key} must be a real number, got ${show(value)}`);
      }
      if (!inRange(spec.range, value)) {
        throw fail("bad_parameter", { scheme: this.name, name: key, value, expected: spec.range.text });
      }
      next[key] = value;
    }
    return new Scheme(this.info, next);
  }

  get name(): string {
    return this.info.name;
  }

  get arity(): number {
    return this.info.arity;
  }

  get linear(): boolean {
    return this.info.linear;
  }

  /** Points attached to each vertex (emitted before the points on its outgoing edge). */
  get vertexSlots(): number {
    return this.info.vertexSlots;
  }
}
