/** Scheme objects: a registry name with immutable parameter values; `withParams` returns a new one.
 * The names, parameters, defaults and ranges come from the core's registry (registry.json). */
import registry from "./registry.json" with { type: "json" };
import { InputError } from "./errors.js";
import { LinearRule, chaikin, dlg4, quartic3, quintic } from "./linear.js";
import type { LocalRule } from "./local.js";
import { Lian4 } from "./lian4.js";
import { RatBez } from "./ratbez.js";
import { Nasri } from "./nasri.js";
import { Lian3 } from "./lian3.js";
import { SabinDodgson } from "./sabinDodgson.js";
import { TOLERANCES } from "./tolerance.js";

export type SchemeInfo = (typeof registry.schemes)[number];
export type Params = Record<string, number>;
export type Rule = { kind: "linear"; rule: LinearRule } | { kind: "local"; rule: LocalRule<unknown> };

/** The registry of built-in schemes, as the core and the CLI list it. */
export const schemes = (): SchemeInfo[] => registry.schemes;

const RANGES: Record<string, (x: number) => boolean> = {
  "a finite number > 0": (x) => x > 0 && Number.isFinite(x),
  "a number in (0, 1)": (x) => x > 0 && x < 1,
  "a number in [0, 1)": (x) => x >= 0 && x < 1,
};

function build(name: string, p: Params): Rule {
  const linear = (masks: [number, number][][]) => {
    const vertexSlots = masks.slice(0, masks.length - 1).findIndex((m) => Math.abs(m.reduce((s, [o, w]) => s + o * w, 0)) > TOLERANCES.VERTEX_SLOT_CENTROID);
    return { kind: "linear" as const, rule: new LinearRule(masks, vertexSlots < 0 ? masks.length - 1 : vertexSlots) };
  };
  const local = (rule: LocalRule<any>) => ({ kind: "local" as const, rule });
  switch (name) {
    case "chaikin": return linear(chaikin());
    case "dlg4": return linear(dlg4(p.w));
    case "quintic": return linear(quintic());
    case "quartic3": return linear(quartic3());
    case "lian4": return local(new Lian4(p.kappa, p.eps));
    case "ratbez": return local(new RatBez());
    case "nasri": return local(new Nasri());
    case "lian3": return local(new Lian3(p.w, true));
    case "lian3b": return local(new Lian3(p.w, false));
    case "sabin_dodgson": return local(new SabinDodgson());
  }
  throw new InputError(`unknown scheme ${JSON.stringify(name)}`);
}

export class Scheme {
  readonly info: SchemeInfo;
  readonly params: Readonly<Params>;
  readonly rule: Rule;

  private constructor(info: SchemeInfo, params: Params) {
    this.info = info;
    this.params = Object.freeze({ ...params });
    this.rule = build(info.name, params);
    Object.freeze(this);
  }

  static named(name: string, params: Params = {}): Scheme {
    const info = registry.schemes.find((s) => s.name === name);
    if (!info) {
      const known = registry.schemes.map((s) => s.name).join(", ");
      throw new InputError(`unknown scheme ${JSON.stringify(name)} (known: ${known})`);
    }
    const defaults = Object.fromEntries(info.params.map((q) => [q.name, q.default]));
    return new Scheme(info, defaults).withParams(params);
  }

  /** A copy with these parameters changed, each checked against its range. */
  withParams(params: Params): Scheme {
    const next = { ...this.params };
    for (const [key, value] of Object.entries(params)) {
      const spec = this.info.params.find((q) => q.name === key);
      if (!spec) {
        const known = this.info.params.map((q) => q.name);
        throw new InputError(`${this.name} has no parameter ${JSON.stringify(key)} (${known.length ? `it takes: ${known.join(", ")}` : "it takes no parameters"})`);
      }
      if (typeof value !== "number" || !RANGES[spec.range](value)) {
        throw new InputError(`${this.name}: parameter ${key} = ${value} is out of range, expected ${spec.range}`);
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
    return this.rule.kind === "linear" ? this.rule.rule.vertexSlots : this.rule.rule.vertexSlots;
  }
}
