/** circlecut for the browser and Node: every scheme of the core, held to the same golden vectors. */

export { type Circle, curvature, incircle } from "./analysis.js";
export { fitArcs, type Piece, pathData as arcPathData, touchPoints } from "./arcs.js";
export { InputError } from "./errors.js";
export { type ParamInfo, type ParamRange, type Preserves, VERSION } from "./registry.js";
export { inRange, type Params, Scheme, type SchemeInfo, schemes } from "./scheme.js";
export { levelSizes, type Options, subdivide, subdivideLevels } from "./subdivide.js";
export { THRESHOLDS } from "./thresholds.js";
export type { Point } from "./vec.js";
