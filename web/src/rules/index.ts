// Written by tools/make_vectors.py (make vectors) from the core's registry: do not edit.
import type { LocalRule } from "../local.js";
import type { PairRule } from "../pairs.js";
import { rule as lian4 } from "./lian4.js";
import { rule as ratbez } from "./ratbez.js";
import { rule as nasri } from "./nasri.js";
import { rule as lian3 } from "./lian3.js";
import { rule as lian3b } from "./lian3b.js";
import { rule as sabinDodgson } from "./sabin_dodgson.js";
import { rule as circleSpline } from "./circle_spline.js";
import { rule as incircleSpline } from "./incircle_spline.js";

export type Params = Readonly<Record<string, number>>;

/** The rule of each nonlinear scheme for (checked) parameter values: a local or a point-normal rule. */
export const RULES: Readonly<Record<string, (params: Params) => LocalRule<unknown> | PairRule>> = {
  lian4: lian4,
  ratbez: ratbez,
  nasri: nasri,
  lian3: lian3,
  lian3b: lian3b,
  sabin_dodgson: sabinDodgson,
  circle_spline: circleSpline,
  incircle_spline: incircleSpline,
};
